"""Runs an .ssp in libcosim with its fixed-step algorithm, one step at a time, and writes every
output of every component after each step as CSV (columns component.variable), for comparison
with lisa-acq's trace. The step is the file's, or the one given in nanoseconds. Run as a
subprocess: libcosim logs to the process's stderr."""

import csv
import sys

from libcosimpy.CosimEnums import CosimVariableCausality, CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver

ssp, steps, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
step_ns = int(sys.argv[4]) if len(sys.argv) > 4 else None
log_output_level(CosimLogLevel.WARNING)
execution = CosimExecution.from_ssp_file(ssp, step_size=step_ns)
observer = CosimObserver.create_last_value()
execution.add_observer(observer)

columns = []  # (header, slave, reference, type)
for info in execution.slave_infos():
    slave, name = info.index, info.name.decode()
    for v in execution.slave_variables(slave):
        if v.causality == CosimVariableCausality.OUTPUT.value and v.type in (
            CosimVariableType.REAL.value, CosimVariableType.INTEGER.value, CosimVariableType.BOOLEAN.value
        ):
            columns.append((f"{name}.{v.name.decode()}", slave, v.reference, v.type))

readers = {
    CosimVariableType.REAL.value: observer.last_real_values,
    CosimVariableType.INTEGER.value: observer.last_integer_values,
    CosimVariableType.BOOLEAN.value: observer.last_boolean_values,
}
with open(out, "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["time"] + [c[0] for c in columns])
    for _ in range(steps):
        if not execution.step(1):
            sys.exit("libcosim step failed")
        t = execution.status().current_time / 1e9  # as lisa-acq turns its nanoseconds into seconds
        w.writerow([repr(t)] + [repr(float(readers[typ](slave, [ref])[0])) for _, slave, ref, typ in columns])
print(f"LIBCOSIM steps={steps} columns={len(columns)}", flush=True)
