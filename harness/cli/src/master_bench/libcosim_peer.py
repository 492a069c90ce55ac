# lisa-acq bench master: libcosim's own loop (simulate_until) over the chain; prints the seconds
# it took, not counting loading.
import sys
import time

from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

ssp, seconds = sys.argv[1], float(sys.argv[2])
log_output_level(CosimLogLevel.WARNING)
execution = CosimExecution.from_ssp_file(ssp)
started = time.perf_counter()
assert execution.simulate_until(target_time=round(seconds * 1e9))
print(time.perf_counter() - started)
