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


from ._soro import RunError, Scene, Simulation, load  # noqa: E402  (SceneError first: _soro raises it)

__all__ = ["RunError", "Scene", "SceneError", "Simulation", "load"]
