"""The README documents every parameter the FMUs declare."""

import re

from fmpy import read_model_description

from conftest import ROOT


def documented_names(text: str) -> set:
    """Names in backquotes, with `a.{b,c}` expanded to a.b and a.c."""
    names = set()
    for token in re.findall(r"`([A-Za-z][\w.{},]*)`", text):
        m = re.fullmatch(r"(.*)\{([^}]*)\}(.*)", token)
        if m:
            names.update(m.group(1) + part + m.group(3) for part in m.group(2).split(","))
        else:
            names.add(token)
    return names


def test_readme_lists_every_plant_parameter(plant_fmu):
    documented = documented_names((ROOT / "README.md").read_text())
    md = read_model_description(str(plant_fmu))
    missing = [v.name for v in md.modelVariables if v.causality == "parameter" and v.name not in documented]
    assert missing == []


def test_readme_lists_every_controller_parameter(controller_fmu):
    documented = documented_names((ROOT / "README.md").read_text())
    md = read_model_description(str(controller_fmu))
    missing = [v.name for v in md.modelVariables
               if v.causality == "parameter" and not v.name.startswith("nominal.")
               and v.name not in documented]
    assert missing == []
    # nominal.* mirrors the plant's parameters of the same names.
    nominal = [v.name[len("nominal."):] for v in md.modelVariables if v.name.startswith("nominal.")]
    assert nominal and all(n in documented for n in nominal)
