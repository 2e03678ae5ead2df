"""The PI controller of the C++ plugin example (examples/controller_plugin/PIEffectorController.h)
written in Python: a PI on the effector error through the Jacobian J = W_ea W_aa^+ (Eq. 12), in
displacement mode. At control sample k, with e_k = y_d - y_k (mm) and T the sampling period:

    I_k = I_{k-1} + T e_k                                (mm.s; frozen on saturated samples)
    delta_a target = delta_a,k + J^+ (kp e_k + ki I_k)   (mm)

Anti-wind-up (conditional integration): I_k takes T e_k only when no target is outside the
actuators' limits ([-maxNegativeDisp, maxPositiveDisp] and delta_a,k +- maxDispVariation) and the
solver held no actuator at a limit at sample k. soro.pinv is soro's pseudo-inverse, so that this
law computes what the C++ one does, bit for bit (a test compares their outputs).
Used by examples/python/pi_beam.xml."""
import numpy as np

import soro


class PI(soro.ControlLaw):
    def __init__(self, kp=0.5, ki=0.0, rankTolerance=1e-9):
        self.kp, self.ki, self.rank_tolerance = kp, ki, rankTolerance
        self.integral = None  # I_k (mm.s), one per effector row

    def compute(self, ctx):
        error = ctx.goal - ctx.measured
        if self.integral is None:
            self.integral = np.zeros_like(error)
        candidate = self.integral + ctx.dt * error
        J_plus = soro.pinv(ctx.J, self.rank_tolerance)
        target = ctx.delta_a + J_plus @ (self.kp * error + self.ki * candidate)
        low = np.maximum(ctx.min_displacement, ctx.delta_a - ctx.max_displacement_variation)
        high = np.minimum(ctx.max_displacement, ctx.delta_a + ctx.max_displacement_variation)
        saturated = bool(np.any(ctx.saturated) or np.any(target < low) or np.any(target > high))
        if not saturated:
            self.integral = candidate
        return {"displacement": target}  # clamped to the limits by the controller, as the C++ law's
