"""Eq. 18 of the seed paper (Zhang et al. 2016) as a Python control law: the CPC experiment's
observer-based closed loop in force mode,

    e = y_k - y_d,    dlambda = -mu W_ea^+ e,    lambda_{k+1} = lambda_k + dlambda,

with W_ea^+ soro's minimum-norm pseudo-inverse (soro.pinv: singular values at or below
rankTolerance x the largest dropped, the one the C++ law uses, so that this law computes what it
does bit for bit). The ControllerTask clamps the tensions to [minForce, maxForce] and reports
those samples saturated, as for every law; the C++ ObserverClosedLoopController also redistributes
an increment that would leave the limits (tensionDistribution="bounded"), which never happens in
the CPC run (0 saturated samples). Used by examples/python/cpc.xml."""
import soro


class CPC(soro.ControlLaw):
    def __init__(self, mu=0.5, rankTolerance=1e-9):
        self.mu = mu
        self.rank_tolerance = rankTolerance

    def compute(self, ctx):
        error = ctx.measured - ctx.goal
        return {"force_increment": -self.mu * (soro.pinv(ctx.W_ea, self.rank_tolerance) @ error)}
