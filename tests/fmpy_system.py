"""A Jacobi master written the way an fmpy user would write one (FMU2Slave, no lisa-acq code):
runs an .ssp as written at a given step and reports, as JSON, the times of the arm's events
m12 re-pointed, and the first communication point at which c21 is locked on the beam m12 sent
after re-pointing (one light time later). Arguments: ssp step stop."""

import json
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

SSD = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"
SSV = "{http://ssp-standard.org/SSP1/SystemStructureParameterValues}"
ssp, step, stop = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])

with tempfile.TemporaryDirectory() as d:
    zipfile.ZipFile(ssp).extractall(d)
    root = ET.parse(Path(d) / "SystemStructure.ssd").getroot()
    slaves, variables = {}, {}
    for c in root.iter(SSD + "Component"):
        name, fmu = c.get("name"), str(Path(d) / c.get("source"))
        md = read_model_description(fmu)
        s = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu), modelIdentifier=md.coSimulation.modelIdentifier,
                      instanceName=name)
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        variables[name] = {v.name: v for v in md.modelVariables}
        for p in c.iter(SSV + "Parameter"):
            (typed,) = list(p)
            kind, text, vr = typed.tag.removeprefix(SSV), typed.get("value"), [variables[name][p.get("name")].valueReference]
            {"Real": lambda: s.setReal(vr, [float(text)]), "Integer": lambda: s.setInteger(vr, [int(text)]),
             "Boolean": lambda: s.setBoolean(vr, [text == "true"])}[kind]()
        s.enterInitializationMode()
        s.exitInitializationMode()
        slaves[name] = s

    def getter(component, variable):
        v = variables[component][variable]
        read = {"Real": slaves[component].getReal, "Integer": slaves[component].getInteger,
                "Boolean": slaves[component].getBoolean}[v.type]
        return lambda: read([v.valueReference])[0]

    def setter(component, variable):
        v = variables[component][variable]
        write = {"Real": slaves[component].setReal, "Integer": slaves[component].setInteger,
                 "Boolean": slaves[component].setBoolean}[v.type]
        return lambda x: write([v.valueReference], [x])

    links = [(getter(c.get("startElement"), c.get("startConnector")), setter(c.get("endElement"), c.get("endConnector")))
             for c in root.iter(SSD + "Connection")]
    pointed_time, locked, light_time = getter("m12", "pointed_time"), getter("c21", "locked"), getter("l12", "light_time")()
    established, k = None, 0
    while k * step < stop and established is None:
        values = [get() for get, _ in links]
        for (_, put), x in zip(links, values):
            put(x)
        for s in slaves.values():
            s.doStep(k * step, step)
        k += 1
        t = k * step
        if pointed_time() >= 0 and t >= pointed_time() + light_time and locked():
            established = t
    print(json.dumps({"scanner_pointed": pointed_time(), "established": established, "light_time": light_time}))
    for s in slaves.values():
        s.terminate()
        s.freeInstance()
