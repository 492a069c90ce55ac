"""Runs one or more container FMUs side by side in one libcosim execution at the host step given
(in nanoseconds) to the stop time given (in seconds), and prints, as JSON, the final value of
every Real output of each, by instance name. Run as a subprocess: libcosim logs to the process's
stderr, and a crash must not take pytest down."""

import json
import sys

from libcosimpy.CosimEnums import CosimVariableCausality, CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

step_ns, stop, fmus = int(sys.argv[1]), float(sys.argv[2]), sys.argv[3:]
log_output_level(CosimLogLevel.WARNING)
execution = CosimExecution.from_step_size(step_size=step_ns)
observer = CosimObserver.create_last_value()
execution.add_observer(observer)
slaves = {}
for i, fmu in enumerate(fmus):
    name = f"container{i}"
    slaves[name] = execution.add_local_slave(CosimLocalSlave(fmu_path=fmu, instance_name=name))
if not execution.simulate_until(target_time=int(round(stop * 1e9))):
    sys.exit("libcosim simulation failed")
final = {}
for name, slave in slaves.items():
    outputs = [v for v in execution.slave_variables(slave)
               if v.causality == CosimVariableCausality.OUTPUT.value and v.type == CosimVariableType.REAL.value]
    values = observer.last_real_values(slave, [v.reference for v in outputs])
    final[name] = {v.name.decode(): float(x) for v, x in zip(outputs, values)}
print(json.dumps({"time": execution.status().current_time / 1e9, "final": final}), flush=True)
