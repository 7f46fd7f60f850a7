"""documentation/index.html of every FMU: strict HTML5 with only defined
character references, links that resolve inside the FMU, the version and the
licence of modelDescription.xml, the wiring of the closed loop as the shipped
SSP has it, and the platform the packed binary really needs."""

import html.entities
import posixpath
import re
import subprocess
import tempfile
import zipfile

import html5lib
import pytest
from fmpy import read_model_description
from fmpy.ssp.ssd import read_ssd

from conftest import FMU_DIR, ROOT, fmu_path

FMUS = ["UaavPlant", "UaavController"]
LICENSE_FILES = ["LICENSE-MIT", "LICENSE-APACHE"]


def page(identifier: str) -> str:
    with zipfile.ZipFile(fmu_path(identifier)) as z:
        return z.read("documentation/index.html").decode("utf-8")


def html5_errors(text: str) -> list:
    """The first error of html5lib's strict HTML5 parser, if any."""
    parser = html5lib.HTMLParser(strict=True)
    try:
        parser.parse(text)
    except html5lib.html5parser.ParseError:
        pass
    return parser.errors


def undefined_references(text: str) -> list:
    """Every `&name;` whose name is not an HTML5 named character reference."""
    return sorted({m for m in re.findall(r"&([A-Za-z][A-Za-z0-9]*);", text)
                   if m + ";" not in html.entities.html5})


def tree(identifier: str):
    return html5lib.parse(page(identifier), namespaceHTMLElements=False)


def table_rows(identifier: str, table_id: str) -> list:
    """The text of each cell of each data row of the table `table_id`."""
    table = tree(identifier).find(f".//table[@id='{table_id}']")
    assert table is not None, f"{identifier}: no table {table_id}"
    rows = [[("".join(td.itertext())) for td in tr.findall("td")] for tr in table.iter("tr")]
    return [r for r in rows if r]


def test_the_checks_catch_what_a_browser_shows_literally():
    bad = "<!DOCTYPE html><html lang=en><title>x</title><p>&Mdot; and &xdot;</p></html>"
    assert html5_errors(bad) != []
    assert undefined_references(bad) == ["Mdot", "xdot"]
    good = "<!DOCTYPE html><html lang=en><title>x</title><p>M&#775; and &minus;</p></html>"
    assert html5_errors(good) == [] and undefined_references(good) == []


@pytest.mark.parametrize("identifier", FMUS)
def test_page_parses_as_strict_html5(identifier):
    assert html5_errors(page(identifier)) == []


@pytest.mark.parametrize("identifier", FMUS)
def test_page_uses_only_defined_character_references(identifier):
    assert undefined_references(page(identifier)) == []


@pytest.mark.parametrize("identifier", FMUS)
def test_relative_links_resolve_to_files_in_the_fmu(identifier):
    names = zipfile.ZipFile(fmu_path(identifier)).namelist()
    hrefs = [a.get("href") for a in tree(identifier).iter("a")]
    local = [h for h in hrefs if not re.match(r"^[a-z]+:", h)]
    assert [f"licenses/{f}" for f in LICENSE_FILES] == [h for h in local if h.startswith("licenses/")]
    for href in local:
        assert posixpath.normpath(posixpath.join("documentation", href)) in names, href


@pytest.mark.parametrize("identifier", FMUS)
def test_licence_texts_are_shipped_and_named_by_the_license_attribute(identifier):
    path = fmu_path(identifier)
    md = read_model_description(str(path))
    named = re.findall(r"documentation/[\w./-]+", md.license)
    assert named == [f"documentation/licenses/{f}" for f in LICENSE_FILES]
    with zipfile.ZipFile(path) as z:
        for f in LICENSE_FILES:
            assert z.read(f"documentation/licenses/{f}") == (ROOT / f).read_bytes(), f


@pytest.mark.parametrize("identifier", FMUS)
def test_page_states_version_copyright_licence_and_project(identifier):
    md = read_model_description(str(fmu_path(identifier)))
    about = {row[0]: row[1] for row in about_rows(identifier)}
    assert about["version"] == md.version
    assert about["author"] == md.author
    assert about["copyright"] == md.copyright
    assert about["licence"] == md.license
    assert "uaav-fmu repository" in about["project"] and "README.md" in about["project"]


def about_rows(identifier: str) -> list:
    """(header, text) of the rows of the version/licence/platform table."""
    table = tree(identifier).find(".//table[@id='about']")
    assert table is not None, f"{identifier}: no table about"
    return [("".join(tr.find("th").itertext()), "".join(tr.find("td").itertext()))
            for tr in table.iter("tr")]


def wiring_from_pages() -> set:
    """(from FMU, output, to FMU, input) of every connection both pages list."""
    seen = []
    for identifier in FMUS:
        for name, source, kind in table_rows(identifier, "connected-inputs"):
            if kind != "not connected":
                fmu, var = source.split(".", 1)
                seen.append(("in", (fmu, var, identifier, name)))
        for name, target, kind in table_rows(identifier, "connected-outputs"):
            for t in target.split(", "):
                fmu, var = t.split(".", 1)
                seen.append(("out", (identifier, name, fmu, var)))
    inputs = {c for side, c in seen if side == "in"}
    outputs = {c for side, c in seen if side == "out"}
    # Each connection appears on both of its ends.
    assert inputs == outputs
    return inputs


def test_the_pages_list_the_connections_of_the_shipped_ssp():
    system = read_ssd(str(FMU_DIR / "UaavClosedLoop.ssp")).system
    fmu_of = {e.name: e.source.rsplit("/", 1)[-1].removesuffix(".fmu") for e in system.elements}
    ssp = {(fmu_of[c.startElement], c.startConnector, fmu_of[c.endElement], c.endConnector)
           for c in system.connections}
    assert len(ssp) == 24
    assert wiring_from_pages() == ssp


@pytest.mark.parametrize("identifier", FMUS)
def test_unconnected_inputs_are_listed_as_such(identifier):
    md = read_model_description(str(fmu_path(identifier)))
    listed = [row[0] for row in table_rows(identifier, "connected-inputs")]
    assert listed == [v.name for v in md.modelVariables if v.causality == "input"]


def glibc_versions(identifier: str) -> set:
    """Every GLIBC_x.y symbol version the packed library's dynamic symbols
    need (`objdump -T`), as tuples of ints."""
    with tempfile.TemporaryDirectory() as tmp:
        with zipfile.ZipFile(fmu_path(identifier)) as z:
            so = z.extract(f"binaries/linux64/{identifier}.so", tmp)
        out = subprocess.run(["objdump", "-T", so], capture_output=True, text=True, check=True).stdout
    return {tuple(int(p) for p in v.split(".")) for v in re.findall(r"GLIBC_([0-9.]+)", out)}


def shipped_glibc() -> str:
    """The glibc fmu-build links the shipped binaries against (SHIPPED_GLIBC)."""
    text = (ROOT / "fmu-build" / "src" / "main.rs").read_text()
    return re.search(r'const SHIPPED_GLIBC: &str = "([0-9.]+)";', text).group(1)


@pytest.mark.parametrize("identifier", FMUS)
def test_no_symbol_of_the_packed_binary_needs_a_glibc_newer_than_2_17(identifier):
    versions = glibc_versions(identifier)
    assert versions, "objdump -T shows no GLIBC symbol version: not a glibc library?"
    newest = max(versions)
    print(f"{identifier}: newest GLIBC symbol version {'.'.join(map(str, newest))}")
    assert newest <= (2, 17), sorted(versions)


@pytest.mark.parametrize("identifier", FMUS)
def test_platform_statement_matches_the_packed_binary(identifier):
    names = zipfile.ZipFile(fmu_path(identifier)).namelist()
    platforms = {n.split("/")[1] for n in names if n.startswith("binaries/") and n.count("/") >= 2}
    assert platforms == {"linux64"}
    about = dict(about_rows(identifier))
    assert about["platforms"].startswith("linux64 only")
    stated = re.search(r"glibc (\d+(?:\.\d+)+) or newer", about["platforms"])
    assert stated, about["platforms"]
    # The page states the glibc fmu-build links against, and the binary
    # needs no newer one.
    assert stated.group(1) == shipped_glibc(), \
        "fmu-build links against another glibc: update PLATFORMS_HTML in src/interface/mod.rs"
    assert max(glibc_versions(identifier)) <= tuple(int(p) for p in stated.group(1).split(".")), \
        "the binary needs a newer glibc than its page states"


def packed_binary(identifier: str) -> bytes:
    with zipfile.ZipFile(fmu_path(identifier)) as z:
        return z.read(f"binaries/linux64/{identifier}.so")


def test_fmu_crates_do_not_depend_on_the_test_harness():
    """The harness (driver, calling-sequence checker, loader, C logger shim,
    fuzzers) is a dev-dependency of the FMU crates, never a normal or build
    one."""
    out = subprocess.run(
        ["cargo", "tree", "--locked", "-e", "normal,build", "--prefix", "none",
         "-p", "uaav-plant", "-p", "uaav-controller"],
        cwd=ROOT, capture_output=True, text=True, check=True).stdout
    crates = {line.split()[0] for line in out.splitlines() if line.strip()}
    assert "fmi2-export" in crates, crates
    assert not crates & {"fmi2-export-testing", "proptest"}, sorted(crates)


@pytest.mark.parametrize("identifier", FMUS)
def test_the_packed_binary_carries_no_test_harness_code(identifier):
    so = packed_binary(identifier)
    # Panic locations name the source files linked in: the layer's are there.
    assert b"crates/fmi2-export/src/" in so
    for needle in (b"crates/fmi2-export-testing/", b"rfmi_capture_logger", b"proptest"):
        assert needle not in so, needle
