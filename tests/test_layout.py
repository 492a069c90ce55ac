"""The workspace's layout holds what docs/architecture.md says: every crate sits in a layer, no
crate depends on a crate of a layer above it, each FMU links only its own physics and no XML
parser, and the build scripts are the known ones."""

import json
import pathlib
import subprocess

import pytest

from conftest import ROOT

# Bottom to top; a crate's layer is the longest prefix of its folder. A crate may depend on
# crates of its own layer or of layers below.
LAYERS = [
    "physics",
    "fmus/fmi",
    "fmus/models",
    "harness/output-files",
    "harness/master",
    "harness/timeline",
    "harness/container",
    "harness/campaign",
    "harness/studies",
    "harness/packaging",
    "harness/cli",
    "python",
    "fuzz",
]

# What each FMU computes with, beside its own crates and the FMI export layer.
# `units` holds the parameter error every physics crate refuses with.
FMU_PHYSICS = {
    "far-field-link": {"far-field", "bounded-cache", "units"},
    "attitude-control": {"attitude", "bounded-cache", "units"},
    "acquisition-camera": {"detector", "units"},
    "ifp-mirror": {"scan", "units"},
}
EXPORT_LAYER = {"fmu-export-core", "fmi2-export", "fmi2-ffi", "fmi3-export", "fmi3-ffi", "fmi2-variable-kinds"}
XML_PARSERS = {"quick-xml", "xml-rs", "roxmltree", "xmlparser", "minidom", "model-description"}


@pytest.fixture(scope="module")
def metadata():
    out = subprocess.run(["cargo", "metadata", "--format-version", "1", "--no-deps", "--locked"], cwd=ROOT,
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def folder(package) -> str:
    return pathlib.Path(package["manifest_path"]).parent.relative_to(ROOT).as_posix()


def layer(path: str) -> int:
    matches = [i for i, prefix in enumerate(LAYERS) if path == prefix or path.startswith(prefix + "/")]
    assert matches, f"{path} is in no layer of docs/architecture.md"
    return max(matches, key=lambda i: len(LAYERS[i]))


def test_no_crate_depends_on_a_layer_above(metadata):
    folders = {p["name"]: folder(p) for p in metadata["packages"]}
    upward = []
    for p in metadata["packages"]:
        for d in p["dependencies"]:
            if d["name"] in folders and layer(folders[d["name"]]) > layer(folders[p["name"]]):
                upward.append(f"{p['name']} ({folders[p['name']]}) -> {d['name']} ({folders[d['name']]})")
    assert not upward, "dependencies on a layer above:\n" + "\n".join(upward)


def test_build_scripts_are_the_known_ones(metadata):
    # The models' variable generators and the importer's C logger (cc, into OUT_DIR): a new build
    # script is reviewed for nested builds and writes outside OUT_DIR before it joins this list.
    known = sorted([f"{m}-variables" for m in FMU_PHYSICS] + ["fmi2-import"])
    scripts = sorted(p["name"] for p in metadata["packages"] for t in p["targets"] if "custom-build" in t["kind"])
    assert scripts == known


@pytest.mark.parametrize("fmu", sorted(FMU_PHYSICS))
def test_fmu_links_only_its_own_physics(fmu, metadata):
    workspace = {p["name"] for p in metadata["packages"]}
    tree = subprocess.run(["cargo", "tree", "--locked", "-p", fmu, "-e", "normal", "--prefix", "none"], cwd=ROOT,
                          check=True, capture_output=True, text=True).stdout
    linked = {line.split()[0] for line in tree.splitlines() if line.strip()}
    own = {fmu, f"{fmu}-variables"} | EXPORT_LAYER | FMU_PHYSICS[fmu]
    assert linked & workspace - own == set(), f"{fmu} links crates it does not compute with"
    assert linked & XML_PARSERS == set(), f"{fmu} links an XML parser"
    assert FMU_PHYSICS[fmu] <= linked, f"{fmu} no longer links its physics: update FMU_PHYSICS"
