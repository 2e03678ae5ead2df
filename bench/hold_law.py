"""A Python control law that does nothing (holds the tensions): with `soro bench control` it
measures the cost of calling a Python law alone (docs/python.md, "Speed"):
    soro bench control examples/python/cpc.xml --duration 9.5 \
        --set Control/controller.file=bench/hold_law.py --set Control/controller.class=Hold \
        --set Control/controller.parameters=
"""
import soro


class Hold(soro.ControlLaw):
    def compute(self, ctx):
        return None
