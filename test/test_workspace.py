"""Workspace-level checks: every package is found by ROS's tools, catkin_lint finds no errors,
every launch file parses, and the entry script behaves."""
import glob
import os
import subprocess
import xml.etree.ElementTree as ET

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SRC = os.path.join(ROOT, "src")


def _package_xmls():
    return sorted(glob.glob(os.path.join(SRC, "**", "package.xml"), recursive=True))


def _names(metapackage):
    out = set()
    for path in _package_xmls():
        root = ET.parse(path).getroot()
        is_meta = root.find("export/metapackage") is not None
        if is_meta == metapackage:
            out.add(root.findtext("name"))
    return out


def _run(*cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, **kw)


def test_layout_of_the_design_card():
    for path in ["src/three_sd_lidar", "src/rosshaun_hw_iface", "src/rosshaun_common/rosshaun_common",
                 "src/au_automow_common/au_automow_common", "src/au_automow_common/automow_maps",
                 "src/au_automow_common/automow_planning", "firmware", "docker", "README.md"]:
        assert os.path.exists(os.path.join(ROOT, path)), path
    for pkg in ["bringup", "description", "msgs", "navigation", "teleop", "sim"]:
        assert os.path.isdir(os.path.join(SRC, "rosshaun_common", f"rosshaun_{pkg}")), pkg


def test_rospack_lists_every_package_and_rosstack_every_metapackage():
    packages = set(_run("rospack", "list-names").stdout.split())
    stacks = set(_run("rosstack", "list-names").stdout.split())
    assert _names(metapackage=False) <= packages
    assert _names(metapackage=True) == {"rosshaun_common", "au_automow_common"}
    assert _names(metapackage=True) <= stacks  # rospack treats metapackages as stacks


def test_metapackages_list_their_members():
    for meta in ("rosshaun_common", "au_automow_common"):
        path = next(p for p in _package_xmls() if ET.parse(p).getroot().findtext("name") == meta)
        members = {e.text for e in ET.parse(path).getroot().findall("exec_depend")}
        siblings = {os.path.basename(d) for d in glob.glob(os.path.join(os.path.dirname(os.path.dirname(path)), "*"))
                    if os.path.isfile(os.path.join(d, "package.xml"))} - {meta}
        assert members == siblings


def test_package_xml_format_and_python_setup():
    for path in _package_xmls():
        root = ET.parse(path).getroot()
        assert root.get("format") in ("2", "3"), path
        pkg_dir = os.path.dirname(path)
        name = root.findtext("name")
        assert os.path.isfile(os.path.join(pkg_dir, "README.md")), f"{name} has no README.md"
        has_module = os.path.isdir(os.path.join(pkg_dir, "src", name))
        cmake = open(os.path.join(pkg_dir, "CMakeLists.txt")).read()
        assert has_module == ("catkin_python_setup()" in cmake), f"{name}: module and catkin_python_setup disagree"
        assert has_module == os.path.isfile(os.path.join(pkg_dir, "setup.py")), name


def test_catkin_lint_reports_no_errors():
    result = _run("catkin_lint", "-W0", "--quiet", SRC)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "error:" not in result.stdout, result.stdout


@pytest.mark.parametrize("launch_file", sorted(glob.glob(os.path.join(SRC, "**", "*.launch"), recursive=True)
                                              + glob.glob(os.path.join(SRC, "**", "*.test"), recursive=True)),
                         ids=lambda p: os.path.relpath(p, SRC))
def test_launch_file_parses(launch_file):
    # roslaunch --files resolves every include, $(find ...) and argument, without starting anything.
    result = _run("roslaunch", "--files", launch_file)
    assert result.returncode == 0, result.stdout + result.stderr


def test_entry_script_help_and_unknown_command():
    assert "setup" in _run("./rosshaun", "help").stdout
    bad = _run("./rosshaun", "no-such-command")
    assert bad.returncode != 0 and "usage" in bad.stderr


def test_ci_calls_the_readme_test_command():
    ci = open(os.path.join(ROOT, ".ci", "run")).read()
    readme = open(os.path.join(ROOT, "README.md")).read()
    assert "./rosshaun test" in ci and "./rosshaun test" in readme


def test_docker_uses_the_same_setup_script():
    dockerfile = open(os.path.join(ROOT, "docker", "Dockerfile")).read()
    assert "./rosshaun setup" in dockerfile and "debian:bookworm" in dockerfile
