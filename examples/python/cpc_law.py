"""Eq. 18 of the seed paper (Zhang et al. 2016) as a Python control law: the CPC experiment's
observer-based closed loop in force mode,

    e = y_k - y_d,    dlambda = -mu W_ea^+ e,    lambda_{k+1} = lambda_k + dlambda,

with W_ea^+ the minimum-norm pseudo-inverse (singular values at or below rankTolerance x the
largest dropped, as soro's C++ law). The C++ ObserverClosedLoopController also bounds the increment
within the force limits when W_ea^+ e would leave them (tensionDistribution="bounded"); this law
reports such a sample instead (it never happens in the CPC run: the test checks that no sample is
saturated). Used by examples/python/cpc.xml."""
import numpy as np

import soro


class CPC(soro.ControlLaw):
    def __init__(self, mu=0.5, rankTolerance=1e-9):
        self.mu = mu
        self.rank_tolerance = rankTolerance

    def compute(self, ctx):
        error = ctx.measured - ctx.goal
        d_lambda = -self.mu * (soro.pinv(ctx.W_ea, self.rank_tolerance) @ error)
        target = ctx.lambda_ + d_lambda
        outside = bool(np.any(target < ctx.min_force) or np.any(target > ctx.max_force))
        return {"force_increment": d_lambda, "limited": outside}
