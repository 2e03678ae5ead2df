"""soro: soft-robot simulation and control with real-time FEM, from Python (docs/python.md).

    import soro
    scene = soro.load("scenes/paper/cpc.xml", set={"Plant/fem.youngModulus": 150})
    sim = soro.Simulation(scene)
    sim.run(duration=2.0)            # as `soro run`, outputs in soro-out/<scene name>
    x = sim.positions("Plant/dofs")  # (n, 3) numpy array, mm
"""


class SceneError(Exception):
    """A scene that does not load: the first error's file, line, column and message, and every
    diagnostic ("file:line:col: error: message") in `diagnostics`."""

    def __init__(self, text, file, line, column, message, diagnostics):
        super().__init__(text)
        self.file = file
        self.line = line
        self.column = column
        self.message = message
        self.diagnostics = list(diagnostics)


class ControlLaw:
    """The base of control laws written in Python, used by a scene's PythonController
    (docs/python.md, "Control laws in Python"):

        class PI(soro.ControlLaw):
            def compute(self, ctx):          # ctx: soro.ControlContext of control sample k
                e = ctx.goal - ctx.measured
                return {"displacement_increment": 0.5 * np.linalg.pinv(ctx.J) @ e}

    One instance per run, made with the controller's parameters as keyword arguments (they become
    attributes unless the class defines its own __init__). compute(ctx) returns None (hold the
    tensions) or a dict with one of "force" (tension targets, mN), "force_increment" (added to
    ctx.lambda_), "displacement" (shortening targets, mm), "displacement_increment" (added to
    ctx.delta_a), m values each, and optionally "limited": True when the limits kept the law from
    what it wanted (the sample is then reported saturated)."""

    def __init__(self, **parameters):
        for name, value in parameters.items():
            setattr(self, name, value)

    def compute(self, ctx):
        raise NotImplementedError(type(self).__name__ + ".compute(ctx) is not defined")


from ._soro import ControlContext, RunError, Scene, Simulation, load, pinv  # noqa: E402  (SceneError, ControlLaw first: _soro uses them)

from .env import Env  # noqa: E402

__all__ = ["ControlContext", "ControlLaw", "Env", "RunError", "Scene", "SceneError", "Simulation", "load", "pinv"]
