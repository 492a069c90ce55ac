# lisa-acq bench master: the Jacobi loop a Python user writes with fmpy's FMU2Slave over the
# chain (read every output, set every input, step every instance); prints the seconds it took,
# not counting loading.
import sys
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

fmu, components, seconds, step = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
md = read_model_description(fmu)
vr = {v.name: v.valueReference for v in md.modelVariables}
unzipped = extract(fmu)
slaves = [FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName=f"p{i + 1}") for i in range(components)]
for s in slaves:
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
u, y = [vr["u"]], [vr["y"]]
steps = round(seconds / step)
started = time.perf_counter()
for k in range(steps):
    values = [s.getReal(y)[0] for s in slaves[:-1]]
    for s, value in zip(slaves[1:], values):
        s.setReal(u, [value])
    t = k * step
    for s in slaves:
        s.doStep(t, step)
print(time.perf_counter() - started)
