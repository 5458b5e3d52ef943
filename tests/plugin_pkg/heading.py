"""Controllers of the test plug-in: good ones, and one per way of breaking the protocol."""

from sptoc.controllers import SPTOC, Controller


class BrakingPD(Controller):
    """A saturated PD, full rudder while the error exceeds the braking distance."""

    name = "braking-pd"

    def step(self, ops, state, t, psi_meas, u_meas, psi_d, psi_s0, r_meas):
        e = ops.atan2(ops.sin(psi_d - psi_meas), ops.cos(psi_d - psi_meas))
        dm = self.design.delta_max
        pd = ops.fmin(dm, ops.fmax(-dm, 4.0 * e - 1.5 * r_meas))
        braking = r_meas * r_meas / (2.0 * self.design.b0 * dm)
        return state, ops.if_else(ops.fabs(e) > braking, dm * ops.sign(e), pd), ()


class MySPTOC(SPTOC):
    """SPTOC's arithmetic under another name: its numbers must be SPTOC's to the last digit."""

    name = "my-sptoc"


class FloatOnly(BrakingPD):
    """The same law in Python's math: runs on floats, not on CasADi symbols."""

    def step(self, ops, state, t, psi_meas, u_meas, psi_d, psi_s0, r_meas):
        import math

        e = math.atan2(math.sin(psi_d - psi_meas), math.cos(psi_d - psi_meas))
        dm = self.design.delta_max
        return state, min(dm, max(-dm, 4.0 * e - 1.5 * r_meas)), ()


class Raises(BrakingPD):
    def step(self, ops, state, t, psi_meas, u_meas, psi_d, psi_s0, r_meas):
        raise ZeroDivisionError("by design")


class Nan(BrakingPD):
    def step(self, ops, state, t, psi_meas, u_meas, psi_d, psi_s0, r_meas):
        return state, float("nan"), ()


class TooMuchRudder(BrakingPD):
    def step(self, ops, state, t, psi_meas, u_meas, psi_d, psi_s0, r_meas):
        return state, 2.0 * self.design.delta_max, ()


class Impure(BrakingPD):
    calls = 0

    def step(self, ops, state, t, psi_meas, u_meas, psi_d, psi_s0, r_meas):
        self.calls += 1
        return state, 0.01 * self.design.delta_max * (self.calls % 2), ()


class GrowingState(BrakingPD):
    state_names = ("n",)

    def initial_state(self, psi0):
        return (0.0,)

    def step(self, ops, state, t, psi_meas, u_meas, psi_d, psi_s0, r_meas):
        return (*state, 1.0), 0.0, ()


class NotAController:
    def step(self, *args):
        return (), 0.0, ()
