"""Loads one FMU in libcosim (FMI Library parser), runs its default experiment with warnings
and errors logged, and prints a summary line. Run as a subprocess so that the C++ log output
can be captured."""

import sys

from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimSlave import CosimLocalSlave

fmu, stop, step = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
log_output_level(CosimLogLevel.WARNING)
execution = CosimExecution.from_step_size(step_size=int(round(step * 1e9)))
slave = execution.add_local_slave(CosimLocalSlave(fmu_path=fmu, instance_name="under_test"))
variables = execution.slave_variables(slave)
ok = execution.simulate_until(target_time=int(round(stop * 1e9)))
print(f"LIBCOSIM variables={len(variables)} simulated={ok}", flush=True)
