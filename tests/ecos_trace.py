"""Runs an .ssp in Ecos (ecospy) with its fixed-step algorithm, one step at a time, and writes
every output of every component after each step as CSV (columns component.variable), for
comparison with lisa-acq's trace. The outputs are those the FMUs' model descriptions declare,
read with fmpy; values are read through Ecos at full precision (its own CSV writer rounds to six
digits). Ecos applies an SSP parameter set only when its name is given to init, so the name the
system's sets share is the last argument (arguments: ssp steps out step parameter_set). Run as a subprocess: Ecos logs to the process's
output."""

import csv
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

from ecospy import EcosSimulation
from fmpy import read_model_description

ssp, steps, out, step, parameter_set = sys.argv[1], int(sys.argv[2]), sys.argv[3], float(sys.argv[4]), sys.argv[5]
SSD = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"

columns = []  # (header, identifier, type)
with tempfile.TemporaryDirectory() as d, zipfile.ZipFile(ssp) as z:
    z.extractall(d)
    root = ET.parse(Path(d) / "SystemStructure.ssd").getroot()
    for component in root.iter(SSD + "Component"):
        name = component.get("name")
        md = read_model_description(str(Path(d) / component.get("source")))
        for v in md.modelVariables:
            if v.causality == "output":
                columns.append((f"{name}.{v.name}", f"{name}::{v.name}", v.type))

with EcosSimulation(ssp_path=ssp, step_size=step) as sim:
    read = {"Real": sim.get_real, "Integer": sim.get_integer, "Enumeration": sim.get_integer,
            "Boolean": sim.get_bool}
    sim.init(parameter_set=parameter_set)
    with open(out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time"] + [c[0] for c in columns])
        for _ in range(steps):
            t = sim.step(1)
            w.writerow([repr(t)] + [repr(float(read[typ](ident))) for _, ident, typ in columns])
    sim.terminate()
print(f"ECOS steps={steps} columns={len(columns)}", flush=True)
