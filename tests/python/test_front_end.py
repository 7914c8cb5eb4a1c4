"""Python as a front end (issue #27): arms from Python data and text against the same arm as a
file, arm.to_yaml back, the command line's commands as methods against their --json output,
and dhgen.plot's figures. Run by ctest (python_module)."""
import json
import os
import re
import subprocess
import sys
import warnings

import numpy as np
import pytest

import dhgen

SOURCE = os.environ["DHGEN_SOURCE_DIR"]
IIWA = os.path.join(SOURCE, "tests", "models", "iiwa14.yaml")
rng = np.random.default_rng(27)


def cli(*args):
    return subprocess.run([os.environ["DHGEN_BINARY"], *args], capture_output=True, text=True)


def iiwa14_dict():
    """tests/models/iiwa14.yaml written out by hand as Python data: KUKA's published DH table
    (d = 0.36, 0.42, 0.4, 0.126 m; alpha = -pi/2, pi/2, pi/2, -pi/2, -pi/2, pi/2, 0)."""
    d = [0.36, 0, 0.42, 0, 0.4, 0, 0.126]
    alpha = ["-pi/2", "pi/2", "pi/2", "-pi/2", "-pi/2", "pi/2", 0]
    mass = [4, 4, 3, 2.7, 1.7, 1.8, 0.3]
    com = [[0, 0.03, 0.12], [0.0003, 0.059, 0.042], [0, 0.03, -0.13], [0, 0.067, 0.034],
           [0.0001, 0.021, -0.076], [0, 0.0006, 0.0004], [0, 0, -0.02]]
    inertia = [[0.1, 0.09, 0.02], [0.05, 0.018, 0.044], [0.08, 0.075, 0.01], [0.03, 0.01, 0.029],
               [0.02, 0.018, 0.005], [0.005, 0.0036, 0.0047], [0.001, 0.001, 0.001]]
    limit = [170, 120, 170, 120, 170, 120, 175]
    return {
        "name": "iiwa14", "convention": "standard", "gravity": [0, 0, -9.81], "task": ["x", "y", "z"],
        "links": [{"joint": "revolute", "a": 0, "alpha": alpha[i], "d": d[i], "theta": 0,
                   "mass": mass[i], "com": com[i], "inertia": inertia[i],
                   "limits": [f"-{limit[i]}*pi/180", f"{limit[i]}*pi/180"]} for i in range(7)]}


def assert_same_kernels(a, b, states=20):
    """Every kernel of a and b equal to the bit at random states."""
    n = a.dof
    Q, QD, QDD = (rng.uniform(-2, 2, (states, n)) for _ in range(3))
    for name, args in [("fk", (Q,)), ("J", (Q,)), ("M", (Q,)), ("g", (Q,)), ("C", (Q, QD)),
                       ("tau", (Q, QD, QDD)), ("Y", (Q, QD, QDD)), ("V", (Q,))]:
        assert np.array_equal(getattr(a, name)(*args), getattr(b, name)(*args)), name


def test_the_iiwa_as_a_dict_is_the_file_to_the_bit():
    with open(IIWA) as f:
        file_text = f.read()
    assert "com: [0, 0.0006, 0.0004]" in file_text  # the dict above copies these rows
    from_file, from_dict = dhgen.load(IIWA), dhgen.Arm.from_dict(iiwa14_dict())
    assert from_dict.name == "iiwa14" and from_dict.dof == 7 and from_dict.backend == "generated"
    assert_same_kernels(from_file, from_dict)
    assert_same_kernels(dhgen.load(IIWA, backend="numeric"),
                        dhgen.Arm.from_dict(iiwa14_dict(), backend="numeric"))


def test_loads_and_to_yaml_give_the_same_arm():
    planar = dhgen.load("planar2r")
    text = planar.to_yaml()
    back = dhgen.loads(text)
    assert back.params == planar.params
    assert_same_kernels(planar, back)
    # Changed parameters are the values written back.
    heavy = planar.with_params(m2=2.5)
    assert "m2: 2.5" in heavy.to_yaml()
    assert_same_kernels(heavy, dhgen.loads(heavy.to_yaml()))
    # A bundled arm with offsets, limits, friction-free rotors: the PUMA 560 through its text.
    puma = dhgen.load("puma560", backend="numeric")
    assert_same_kernels(puma, dhgen.loads(puma.to_yaml(), backend="numeric"))
    # loads of the file's own text is the file's arm.
    with open(os.path.join(SOURCE, "robots", "stanford.yaml")) as f:
        assert_same_kernels(dhgen.load("stanford"), dhgen.loads(f.read()))


def test_a_modified_dh_arm_in_millimetres_and_degrees_round_trips(tmp_path):
    data = {"name": "craig3", "convention": "modified", "units": ["mm", "deg"], "gravity": [0, 0, -9.81],
            "parameters": {"m3": 1.5},
            "links": [{"joint": "revolute", "a": 0, "alpha": 0, "d": 0, "theta": 0},
                      {"joint": "revolute", "a": 100, "alpha": -90, "d": 20, "theta": 10,
                       "mass": 2, "com": [150, 0, 0], "inertia": {"xx": 0.01, "yy": 0.02, "zz": 0.02}},
                      {"joint": "prismatic", "a": 300, "alpha": 90, "d": 0, "theta": 0,
                       "mass": "m3", "com": [0, 0, -50], "inertia": [0.004, 0.004, 0.001],
                       "limits": [0, 400], "G": 50, "Jm": 1e-5, "B": 1e-4}]}
    arm = dhgen.Arm.from_dict(data, backend="numeric")
    path = tmp_path / "craig3.yaml"
    path.write_text(arm.to_yaml())
    assert_same_kernels(arm, dhgen.load(str(path), backend="numeric"))
    # In metres and radians, exactly: row 2's a is 100 mm, its alpha -90 degrees.
    text = arm.to_yaml()
    assert "units" not in text and "a: (100 / 1000)" in text and "alpha: (((-90) * pi) / 180)" in text
    # and the same data as YAML text is the same arm (the loader is the file's).
    import yaml
    assert_same_kernels(arm, dhgen.loads(yaml.safe_dump(data), backend="numeric"))


def test_dict_problems_are_located_by_key_path():
    data = iiwa14_dict()
    data["links"][1]["a"] = "l9"
    data["links"][2]["mass"] = -3
    data["links"][3]["joint"] = "hinge"
    with pytest.raises(dhgen.ModelError) as error:
        dhgen.Arm.from_dict(data)
    lines = str(error.value).split("\n")
    assert lines[0].startswith("Arm.from_dict: field 'links[2].a' (lists count from 1): ")
    assert "unknown parameter 'l9'" in lines[0]
    assert any(line.startswith("Arm.from_dict: field 'links[4].joint'") for line in lines)
    assert any(line.startswith("Arm.from_dict: field 'links[3].mass'") and "negative mass" in line
               for line in lines)
    assert lines[-1] == "3 problems in Arm.from_dict"
    assert ":1:" not in str(error.value)  # no line: the data has none
    with pytest.raises(TypeError, match=r"links\[1\]\.com\[2\]: expected a dict, a list"):
        bad = iiwa14_dict()
        bad["links"][0]["com"][1] = object()
        dhgen.Arm.from_dict(bad)
    with pytest.raises(TypeError, match="expected string keys"):
        dhgen.Arm.from_dict({"name": "x", 3: 4})
    looped = iiwa14_dict()
    looped["links"][0]["com"].append(looped["links"][0]["com"])
    with pytest.raises(TypeError, match="levels of lists and dicts"):
        dhgen.Arm.from_dict(looped)
    # A string cannot smuggle YAML structure in: it stays one value.
    injected = iiwa14_dict()
    injected["links"][0]["d"] = "0.36]\nlinks: []"
    with pytest.raises(dhgen.ModelError, match=r"links\[1\]\.d"):
        dhgen.Arm.from_dict(injected)


def located_messages(data, tmp_path):
    """The loader's messages for `data` as a dict and as the same data in a YAML file: the
    ModelError's lines (or the warnings) of each."""
    import yaml
    path = tmp_path / "arm.yaml"
    text = yaml.safe_dump(data, sort_keys=False)
    path.write_text(text)
    out = []
    for load in (lambda: dhgen.Arm.from_dict(data, backend="numeric"),
                 lambda: dhgen.load(str(path), backend="numeric")):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                load()
                out.append([str(w.message) for w in caught])
            except dhgen.ModelError as e:
                out.append(str(e).split("\n"))
    return out[0], out[1], text.split("\n"), str(path)


def line_of(lines, text):
    """The 1-based line of the first of `lines` holding `text`."""
    return next(i + 1 for i, line in enumerate(lines) if text in line)


def test_duplicate_names_and_warnings_of_a_dict_have_no_line(tmp_path):
    def rows():
        return [{"name": "upper", "joint": "revolute", "a": 0.3, "mass": 1, "com": [-0.15, 0, 0],
                 "inertia": [0, 0.01, 0.01]},
                {"name": "fore", "joint": "revolute", "a": 0.25},
                {"name": "hand", "joint": "revolute", "a": 0.1}]
    # A duplicate link name: by key path from a dict, by line too from the file.
    data = {"name": "dup", "gravity": [0, -9.81, 0], "links": rows()}
    data["links"][2]["name"] = "upper"
    from_dict, from_file, text, path = located_messages(data, tmp_path)
    assert from_dict == ["Arm.from_dict: field 'links[3]' (lists count from 1): duplicate link "
                         "name 'upper' (also links[1])"]
    first, third = [i + 1 for i, t in enumerate(text) if "name: upper" in t]
    assert from_file == [f"{path}:{third}: field 'links[3]' (lists count from 1): duplicate link "
                         f"name 'upper' (also links[1], line {first})"]
    # Each warning of the loader: an angle beyond 2 pi, a length in millimetres, an unused
    # parameter, allow_nonphysical_inertia with every inertia physical, no gravity.
    data = {"name": "warned", "parameters": {"spare": 1}, "allow_nonphysical_inertia": True,
            "links": rows()}
    data["links"][1]["alpha"] = 90
    data["links"][2]["a"] = 100
    from_dict, from_file, text, path = located_messages(data, tmp_path)
    alpha, a = line_of(text, "alpha: 90"), line_of(text, "a: 100")
    allow = line_of(text, "allow_nonphysical_inertia")
    expected = [
        "no gravity given: (0, 0, -9.81) m/s^2, along -z of the base frame",
        "links[2].alpha{} is 90 rad, more than 2 pi in magnitude: did you mean degrees? (set "
        "angles: degrees)".format,
        "allow_nonphysical_inertia is set{} but every inertia is physical".format,
        "parameter 'spare' is never used",
        "links[3].a{} is 100 m while the arm's other lengths are below 1 m: did you mean "
        "millimetres? (set units: mm)".format]
    def located(source, lines):
        return sorted(source + ": " + (e(lines.pop(0)) if callable(e) else e) for e in expected)
    assert sorted(from_dict) == located("Arm.from_dict", ["", "", ""])
    assert sorted(from_file) == located(path, [f" (line {alpha})", f" (line {allow})", f" (line {a})"])
    assert not any("line" in w for w in from_dict)


def test_loads_locates_problems_by_line_and_warns():
    with pytest.raises(dhgen.ModelError, match=r"^<text>:4: field 'links\[1\].joint'"):
        dhgen.loads("name: x\ngravity: [0, 0, -9.81]\nlinks:\n  - joint: hinge\n")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        dhgen.loads("name: onejoint\nlinks:\n  - {joint: revolute, a: 0.3}\n", backend="numeric")
    assert any("no gravity given" in str(w.message) for w in caught)


def test_a_dict_arm_is_compiled_once_into_the_kernel_cache(tmp_path):
    env = dict(os.environ, DHGEN_CACHE=str(tmp_path / "cache"))
    script = ("import dhgen\ndata = {'name': 'onelink', 'gravity': [0, -9.81, 0], 'links': "
              "[{'joint': 'revolute', 'a': 0.5, 'mass': 2, 'com': [-0.25, 0, 0], 'inertia': [0, 0.04, 0.04]}]}\n"
              "for _ in range(2):\n    print(dhgen.Arm.from_dict(data).g([0.3])[0])\n")
    runs = [subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True)
            for _ in range(2)]
    for run in runs:
        assert run.returncode == 0, run.stderr
        # g = m g l_c cos q for the one rod (docs/methods.md section 2).
        assert [float(v) for v in run.stdout.split()] == pytest.approx([2 * 9.81 * 0.25 * np.cos(0.3)] * 2, rel=1e-14)
    assert runs[0].stderr.count("compiling kernels for onelink") == 1
    assert "compiling" not in runs[1].stderr
    assert len(os.listdir(tmp_path / "cache")) == 1


def test_every_kernel_has_a_method_shaped_as_its_table_entry():
    """Shapes from runtime/kernels.hpp's table (KernelInfo rows x cols), written out for an arm
    with n = 7 joints, m = 3 task rows and b base parameters: a kernel added to the table
    without its method, or a method shaped otherwise, fails here."""
    arm = dhgen.Arm.from_dict(iiwa14_dict(), backend="numeric")
    n, m, b = 7, 3, len(arm.base_columns)
    # kernel: (method, inputs (1: q; 2: q, qd; 3: q, qd, qdd or tau), shape)
    table = {"fk": ("fk", 1, (4, 4)), "frames": ("frames", 1, (7, 4, 4)),
             "jacobian": ("J", 1, (m, n)), "jacobian_geometric": ("Jgeo", 1, (6, n)),
             "jacobian_dot": ("Jdot", 2, (m, n)), "mass_matrix": ("M", 1, (n, n)),
             "coriolis": ("C", 2, (n, n)), "gravity": ("g", 1, (n,)),
             "inverse_dynamics": ("tau", 3, (n,)), "kinetic_energy": ("T", 2, ()),
             "potential_energy": ("V", 1, ()), "friction": ("tau_f", 2, (n,)),
             "forward_dynamics": ("qdd", 3, (n,)), "mass_matrix_inverse": ("Minv", 1, (n, n)),
             "inverse_dynamics_derivatives": ("dtau", 3, (n, 2 * n)),
             "regressor": ("Y", 3, (n, 10 * n)), "regressor_base": ("Yb", 3, (n, b)),
             "jacobian_hessian": ("dJ", 1, (m, n * n)), "manipulability_gradient": ("dw", 1, (n,))}
    kernels = dhgen.load("planar2r").compare(samples=1)["kernels"]  # every kernel of the table
    assert set(kernels) <= set(table), set(kernels) - set(table)
    q = np.array([0.3, -0.5, 0.7, 1.1, -0.4, 0.6, 0.2])
    for name, (method, takes, shape) in table.items():
        f = getattr(arm, method)
        assert np.shape(f(*[q] * takes)) == shape, name
        if name != "frames":  # (N, ...) for N states
            assert np.shape(f(*[np.tile(q, (5, 1))] * takes)) == (5, *shape), name


def test_repr_html_is_the_dh_table():
    html = dhgen.load("puma560")._repr_html_()
    assert html.startswith("<table>") and html.count("<tr>") == 1 + 6
    assert "<td>0.4318</td>" in html  # a2 of the PUMA 560 (Corke)


def test_view_is_the_command_lines_page(tmp_path):
    """arm.view(q) is `dhgen view --q` byte for byte, and a notebook shows it in an iframe whose
    srcdoc holds the page escaped (no raw tag of the page can end the attribute)."""
    if not os.path.exists("/usr/share/javascript/three/three.min.js"):
        pytest.skip("three.js is not installed (libjs-three)")
    view = dhgen.load("puma560").view([0.1, -0.5, 0.7, 0.2, 0.3, -0.4])
    run = cli("view", "puma560", "--q", "0.1,-0.5,0.7,0.2,0.3,-0.4", "-o", str(tmp_path / "v.html"))
    assert run.returncode == 0, run.stderr
    assert view.html == (tmp_path / "v.html").read_text()
    view.save(str(tmp_path / "w.html"))
    assert (tmp_path / "w.html").read_text() == view.html
    shown = view._repr_html_()
    assert shown.startswith('<iframe srcdoc="') and shown.endswith("></iframe>")
    inner = shown[len('<iframe srcdoc="'):shown.index('" style=')]
    assert '"' not in inner and "<" not in inner and "&lt;script" in inner
    with pytest.raises(ValueError):
        dhgen.load("puma560").view([0.1, 0.2])


def test_frames_end_in_fk():
    arm = dhgen.load("panda")
    q = rng.uniform(-1, 1, 7)
    F = arm.frames(q)
    assert F.shape[1:] == (4, 4) and np.array_equal(F[-1], arm.fk(q))


def printed_json(*args):
    run = cli(*args)
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout)


def test_compare_is_the_command_lines():
    arm = dhgen.load("planar2r")
    result = arm.compare(samples=20, seed=3, tolerance=1e-9)
    written = printed_json("compare", "planar2r", "--samples", "20", "--seed", "3", "--json")
    assert result["check"] == written["check"] and result["check"]["passed"]
    assert result["backends"] == written["backends"] == ["generated", "numeric", "kdl"]
    # The same random states: the same errors (timings differ from run to run).
    for kernel, values in written["kernels"].items():
        assert result["kernels"][kernel]["error"] == values["error"], kernel
    assert result["identities"] == written["identities"]


def test_urdf_is_the_command_lines():
    assert dhgen.load("puma560").urdf() == cli("urdf", "puma560").stdout
    arm = dhgen.Arm.from_dict(iiwa14_dict(), backend="numeric")
    assert arm.urdf() == cli("urdf", IIWA).stdout


def test_ik_of_a_point_and_a_pose_are_the_command_lines():
    arm = dhgen.load("puma3")
    point = [0.3, 0.2, 0.4]
    result = arm.ik(point=point)
    written = printed_json("ik", "puma3", "--point", "0.3,0.2,0.4", "--json")
    assert result["method"] == written["method"] == "numeric"
    assert np.array_equal(result["q"], np.array([s["q"] for s in written["solutions"]]))
    for q in result["q"]:
        assert np.abs(arm.fk(q)[:3, 3] - point).max() < 1e-9
    puma = dhgen.load("puma560")
    T = puma.fk([0.3, -0.4, 0.5, 0.6, -0.7, 0.8])
    closed = puma.ik(pose=T)
    written = printed_json("ik", "puma560", "--pose", "%.17g,%.17g,%.17g,0,0,0" % tuple(T[:3, 3]), "--json")
    assert closed["method"] == "closed" and written["method"] == "closed"
    assert min(np.abs(s - [0.3, -0.4, 0.5, 0.6, -0.7, 0.8]).max() for s in closed["q"]) < 1e-9
    for s in closed["q"]:
        assert np.abs(puma.fk(s) - T).max() < 1e-12
    with pytest.raises(ValueError, match="exactly one of pose and point"):
        puma.ik()


def test_identify_from_an_array_and_a_csv_is_the_command_lines(tmp_path):
    arm = dhgen.load("planar2r")
    Q, QD, QDD = (rng.uniform(-2, 2, (60, 2)) for _ in range(3))
    data = np.hstack([Q, QD, QDD, arm.tau(Q, QD, QDD) + rng.normal(0, 1e-3, (60, 2))])
    csv = tmp_path / "samples.csv"
    np.savetxt(csv, data, delimiter=",", header="q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2", comments="",
               fmt="%.17g")
    from_array, from_csv = arm.identify(data), arm.identify(str(csv))
    written = printed_json("identify", "planar2r", "--data", str(csv), "--json")
    assert from_csv == written
    for a, b in zip(from_array["base"], written["base"]):
        assert abs(a["estimate"] - b["estimate"]) <= 1e-12 * max(1, abs(b["estimate"]))
        # noise 1e-3 N m on 120 equations: every estimate within 5 sigma of the model's value
        assert abs(a["estimate"] - a["model"]) <= 5 * a["sigma"] + 1e-12
    with pytest.raises(ValueError, match=r"expected an \(N, 8\) array"):
        arm.identify(np.zeros((10, 7)))


def test_place_is_the_command_lines(tmp_path):
    arm = dhgen.load("planar2r")
    result = arm.place(length=0.1, time=1.0, samples=100, radii=[0.2, 0.3], angles=[0.0, 1.0, 2.0])
    written = printed_json("place", "planar2r", "--length", "0.1", "--time", "1", "--samples", "100",
                           "--radii", "0.2,0.3", "--angles", "0,1,2", "--json", "--no-figures",
                           "--out", str(tmp_path))
    energies = result.pop("E")
    assert result == written
    assert energies.shape == (6,) and energies.min() == written["cheapest"]["E"]
    # The cheapest placement's energy is arm.energy's of the same chord.
    c = written["cheapest"]
    mid, h = np.array(c["anchor"]), c["heading"]
    half = 0.05 * np.array([np.cos(h), np.sin(h)])
    alone = arm.energy(from_=mid - half, to=mid + half, time=1.0, samples=100)
    assert abs(alone["E"] - c["E"]) <= 1e-9 * c["E"]


PLACE_FORMS = [
    # (robot, arm.place's keywords, the same as dhgen place's options)
    ("planar2r", dict(radii=[0.25, 0.35], angles=[0.3, 1.3], chords=True),
     ["--radii", "0.25,0.35", "--angles", "0.3,1.3", "--chords"]),
    ("planar2r", dict(radii=[0.3], angles=[0.0, 1.0], orientations=[0.0, 1.5707963267948966]),
     ["--radii", "0.3", "--angles", "0,1", "--orientations", "0,1.5707963267948966"]),
    ("planar2r", dict(grid=[[0.2, 0.3], [0.0, 0.1]], headings=[0.0, 0.7]),
     ["--grid", "0.2,0.3;0,0.1", "--headings", "0,0.7"]),
    ("planar2r", dict(path="arc", arc_angle=1.2, radii=[0.3], angles=[0.5], profile="quintic"),
     ["--path", "arc", "--arc-angle", "1.2", "--radii", "0.3", "--angles", "0.5", "--profile", "quintic"]),
    ("planar2r", dict(path="halfsine", amplitude=0.02, radii=[0.3], angles=[0.5], profile="trapezoid",
                      accel_time=0.3, power="signed", quadrature="trapezoid", branch="elbow-up"),
     ["--path", "halfsine", "--amplitude", "0.02", "--radii", "0.3", "--angles", "0.5", "--profile",
      "trapezoid", "--accel-time", "0.3", "--power", "signed", "--quadrature", "trapezoid",
      "--branch", "elbow-up"]),
    ("planar2r", dict(radii=[0.3], angles=[0.5, 1.0], start=[0.2, 1.6]),
     ["--radii", "0.3", "--angles", "0.5,1", "--start", "0.2,1.6"]),
    # three task rows: the plane xz through an origin
    ("puma3", dict(radii=[0.3, 0.4], angles=[0.2, 0.8], plane="xz", origin=[0.1, 0.15, 0.2]),
     ["--radii", "0.3,0.4", "--angles", "0.2,0.8", "--plane", "xz", "--origin", "0.1,0.15,0.2"]),
    # rows and joints selected, the others held at q
    ("puma560", dict(rows=["x", "z"], joints=[2, 3], q=[0.1, -0.3, 0.6, 0, 0.4, 0], radii=[0.45],
                     angles=[0.3, 0.6], origin=[0.0, 0.1]),
     ["--rows", "x,z", "--joints", "2,3", "--q", "0.1,-0.3,0.6,0,0.4,0", "--radii", "0.45",
      "--angles", "0.3,0.6", "--origin", "0,0.1"]),
    # a redundant task (two rows, three joints) and its null-space motion
    ("puma3", dict(rows=["x", "z"], q=[0.3, -0.4, 0.9], radii=[0.35], angles=[0.2, 0.6],
                   nullspace="joint-limits"),
     ["--rows", "x,z", "--q", "0.3,-0.4,0.9", "--radii", "0.35", "--angles", "0.2,0.6",
      "--nullspace", "joint-limits"]),
]


@pytest.mark.parametrize("robot, keywords, options", PLACE_FORMS)
def test_place_takes_every_task_form_of_the_command_line(tmp_path, robot, keywords, options):
    result = dhgen.load(robot).place(length=0.1, time=1.0, samples=40, **keywords)
    written = printed_json("place", robot, "--length", "0.1", "--time", "1", "--samples", "40",
                           *options, "--json", "--no-figures", "--out", str(tmp_path))
    energies = result.pop("E")
    assert result == written
    assert written["failed"] < written["placements"] == len(energies)
    # Each placement's energy is placements.csv's (NaN where it failed).
    import csv
    with open(tmp_path / "placements.csv") as f:
        table = list(csv.DictReader(f))
    listed = [float(r["E"]) if r["ok"] == "1" else np.nan for r in table]
    assert np.array_equal(energies, listed, equal_nan=True)


def test_place_refuses_what_the_command_line_refuses():
    planar, puma3 = dhgen.load("planar2r"), dhgen.load("puma3")
    with pytest.raises(ValueError, match="drop orientations"):
        planar.place(radii=[0.3], angles=[0.0], chords=True, orientations=[0.0])
    with pytest.raises(ValueError, match="plane: only for three task rows"):
        planar.place(radii=[0.3], angles=[0.0], plane="xz")
    with pytest.raises(ValueError, match="two or three task rows"):
        planar.place(radii=[0.3], angles=[0.0], rows=["x"])
    with pytest.raises(ValueError, match="expected xy, xz or yz"):
        puma3.place(radii=[0.3], angles=[0.0], plane="zx")
    with pytest.raises(ValueError, match="needs accel_time"):
        planar.place(radii=[0.3], angles=[0.0], profile="trapezoid")


def test_generate_is_the_command_lines(tmp_path):
    arm = dhgen.load("planar2r")
    result = arm.generate(str(tmp_path / "py"), latex=True)
    written = printed_json("generate", "planar2r", "-o", str(tmp_path / "cli"), "--json")
    for key in ["robot", "inverse_kinematics", "kernels", "base_parameters"]:
        assert result[key] == written[key], key
    assert result["folder"] == str(tmp_path / "py" / "planar2r")
    for ext in ["hpp", "cpp"]:
        assert ((tmp_path / "py" / "planar2r" / f"planar2r.{ext}").read_text()
                == (tmp_path / "cli" / "planar2r" / f"planar2r.{ext}").read_text())
    assert (tmp_path / "py" / "planar2r" / "planar2r.tex").exists()


def test_plots_are_figures_of_the_same_data(tmp_path):
    import sys
    import dhgen.plot
    assert dhgen.plot.__file__.endswith(os.path.join("dhgen", "plot.py"))
    from matplotlib.figure import Figure
    planar = dhgen.load("planar2r")
    fig = dhgen.plot.arm(planar, [0.5, 1.0])
    assert isinstance(fig, Figure) and fig.axes[0].name == "rectilinear"
    line = fig.axes[0].lines[0]
    # base origin, elbow, end point: the 2R's forward kinematics (docs/methods.md section 2)
    assert np.allclose(line.get_xdata(), [0, 0.25 * np.cos(0.5), 0.25 * np.cos(0.5) + 0.25 * np.cos(1.5)])
    assert dhgen.plot.arm(dhgen.load("puma560"), np.zeros(6)).axes[0].name == "3d"
    m = planar.map(radii=(0.05, 0.45, 9), angles=24)
    heat = dhgen.plot.heat(m, "kappa_r")
    with pytest.raises(ValueError, match="no column 'kappa'"):
        dhgen.plot.heat(m, "kappa")
    points = [[0.25, 0.0], [0.3, 0.1], [0.2, 0.2]]
    by_points = dhgen.plot.ellipses(planar, points=points, branch="elbow-down")
    # The first ellipse's widest extent is its major semi-axis (docs/methods.md section 5:
    # 0.306186 at (0.25, 0)) times the scale in the title.
    x, y = by_points.axes[0].lines[0].get_data()
    scale = float(by_points.axes[0].get_title().split("x ")[1].rstrip(")"))
    assert np.hypot(x - 0.25, y).max() == pytest.approx(0.306186 * scale, rel=1e-4)
    by_map = dhgen.plot.ellipses(planar, map=m, every=3)
    energy = planar.energy(from_=[0.3, 0.1], to=[0.1, 0.3], time=1.0, samples=200, series=True)
    traj = dhgen.plot.trajectory(energy)
    s = energy["series"]
    assert s["E_cumulative"][-1] == pytest.approx(energy["E"], rel=1e-3)
    assert np.array_equal(traj.axes[2].lines[0].get_ydata(), s["E_cumulative"])
    for name, f in [("arm", fig), ("heat", heat), ("ellipses_points", by_points),
                    ("ellipses_map", by_map), ("trajectory", traj)]:
        path = tmp_path / f"{name}.png"
        f.savefig(path)
        assert path.stat().st_size > 5000
        if os.environ.get("DHGEN_PLOT_DIR"):  # to look at them
            f.savefig(os.path.join(os.environ["DHGEN_PLOT_DIR"], f"{name}.png"))


def drawn_centres(fig):
    """The centres of a figure's ellipses: the mean of each outline's 72 distinct vertices."""
    return np.array([np.mean(np.array(l.get_data())[:, :-1], axis=1)
                     for l in fig.axes[0].lines if l.get_gid() == "ellipse"])


def test_acceleration_ellipses_are_drawn_about_the_command_lines_centres(tmp_path):
    import dhgen.plot
    planar = dhgen.load("planar2r")  # gravity in its plane: -J M^-1 g is far from zero
    points, scale = [[0.25, 0.0], [0.3, 0.1], [0.2, 0.2]], 0.004
    fig = dhgen.plot.ellipses(planar, points=points, kind="acceleration", branch="elbow-down",
                              scale=scale)
    written = [printed_json("ellipse", "planar2r", "--point", f"{p[0]},{p[1]}", "--branch",
                            "elbow-down", "--json")["acceleration"]["center"] for p in points]
    assert np.abs(np.array(written)).max() > 5  # m/s^2: a shift worth drawing
    assert np.abs(drawn_centres(fig) - (np.array(points) + scale * np.array(written))).max() < 1e-12
    # The velocity ellipse has no shift: centred on its point.
    velocity = dhgen.plot.ellipses(planar, points=points, branch="elbow-down", scale=scale)
    assert np.abs(drawn_centres(velocity) - points).max() < 1e-12
    # A map's acceleration ellipses about its acc_center columns (map.csv's).
    m = planar.map(radii=(0.1, 0.4, 4), angles=6)
    by_map = dhgen.plot.ellipses(planar, map=m, kind="acceleration", scale=scale)
    c, v = m["columns"], m["values"]
    drawn = v[(v[:, c.index("reachable")] == 1) & (v[:, c.index("singular")] == 0)]
    expected = (drawn[:, [c.index("x"), c.index("y")]]
                + scale * drawn[:, [c.index("acc_center_x"), c.index("acc_center_y")]])
    assert len(drawn) > 10 and np.abs(drawn_centres(by_map) - expected).max() < 1e-12
    fig.savefig(tmp_path / "acceleration.png")
    if os.environ.get("DHGEN_PLOT_DIR"):
        fig.savefig(os.path.join(os.environ["DHGEN_PLOT_DIR"], "acceleration_ellipses.png"))


def test_matplotlib_is_imported_only_when_a_plot_is_drawn():
    run = subprocess.run([sys.executable, "-c", "import sys, dhgen, dhgen.plot; "
                          "print('matplotlib' in sys.modules)"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == "False"


def test_the_readmes_python_example_runs_in_ten_lines(tmp_path):
    """README.md's Python section: §1 (an arm from a dict, to_yaml, loads) and §3 (plots) in
    ten lines, run as a newcomer would paste them."""
    with open(os.path.join(SOURCE, "README.md")) as f:
        readme = f.read()
    section = readme[readme.index("### Python"):]
    start = section.index("```python\n") + len("```python\n")
    block = section[start:section.index("\n```", start)]
    assert len(block.split("\n")) <= 10
    assert "Arm.from_dict" in block and "to_yaml" in block and "dhgen.plot" in block
    path = os.pathsep.join(os.path.abspath(p) for p in os.environ["PYTHONPATH"].split(os.pathsep))
    run = subprocess.run([sys.executable, "-c", block], cwd=tmp_path, capture_output=True, text=True,
                         env=dict(os.environ, PYTHONPATH=path))
    assert run.returncode == 0, run.stderr
    for png in ["arm.png", "kappa_r.png"]:
        assert (tmp_path / png).stat().st_size > 5000


def planar2r_dict():
    """robots/planar2r.yaml written out by hand as Python data (thesis table 2.2)."""
    def rod(name, l, m):
        return {"name": name, "joint": "revolute", "a": l, "alpha": 0, "d": 0, "theta": 0,
                "mass": m, "com": [f"-{l}/2", 0, 0], "inertia": [0, f"{m}*{l}^2/12", f"{m}*{l}^2/12"]}
    return {"name": "planar2r",
            "description": "Planar 2R arm in a vertical plane, thesis table 2.2 (uniform thin rods)",
            "convention": "standard", "gravity": [0, -9.81, 0],
            "task": ["x", "y"], "parameters": {"l1": 0.25, "l2": 0.25, "m1": 1.0, "m2": 1.0},
            "links": [rod("shoulder", "l1", "m1"), rod("elbow", "l2", "m2")]}


def canonical(x):
    """`x` (dicts, lists, arrays, numbers) as JSON text that equal results share to the bit."""
    def plain(v):
        if isinstance(v, dict):  # less the hash of the model's text (a file's, or the dict's
            # JSON) and the time taken
            return {str(k): plain(w) for k, w in v.items()
                    if "sha256" not in str(k) and "seconds" not in str(k)}
        if isinstance(v, np.ndarray):
            return plain(v.tolist())
        if isinstance(v, (list, tuple)):
            return [plain(w) for w in v]
        return repr(v) if isinstance(v, float) else v
    return json.dumps(plain(x), sort_keys=True)


def test_every_method_of_a_dict_arm_is_the_files(tmp_path):
    """Each method of the command line on planar2r from Python data and from its file: the same
    results (timings aside), so the numbers tested against the command line for the file hold
    for a Python-defined arm."""
    file, data = dhgen.load("planar2r"), dhgen.Arm.from_dict(planar2r_dict())
    assert_same_kernels(file, data)
    Q, QD, QDD = (rng.uniform(-2, 2, (40, 2)) for _ in range(3))
    samples = np.hstack([Q, QD, QDD, file.tau(Q, QD, QDD)])
    calls = {
        "compare": lambda a: {k: v["error"] for k, v in a.compare(samples=5, seed=2)["kernels"].items()},
        "ik": lambda a: a.ik(point=[0.3, 0.1]),
        "ellipse": lambda a: a.ellipse(point=[0.3, 0.1], branch="elbow-down", samples=100),
        "map": lambda a: a.map(radii=(0.1, 0.4, 4), angles=6),
        "energy": lambda a: a.energy(from_=[0.3, 0.1], to=[0.1, 0.3], time=1.0, samples=50, series=True),
        "place": lambda a: a.place(length=0.1, samples=40, radii=[0.2, 0.3], angles=[0.0, 1.0]),
        "sweep": lambda a: a.sweep(params={"l2": (0.2, 0.3, 3)}, radii=(0.05, 0.45, 5), angles=8),
        "optimise": lambda a: a.optimise(from_=[0.3, 0.1], to=[0.1, 0.3], vary={"amplitude": (-0.05, 0.05)},
                                         path="halfsine", time=1.0, samples=40, starts=1),
        "identify": lambda a: a.identify(samples),
        "urdf": lambda a: a.urdf(),
        "to_yaml": lambda a: a.to_yaml(),
        "generate": lambda a: {k: v for k, v in a.generate(str(tmp_path / a.backend / str(id(a)))).items()
                               if k != "folder"},
        # the page names the model's source: the file's path, or Arm.from_dict
        "view": lambda a: re.sub(r'"source":"[^"]*"', "", a.view([0.3, 0.5]).html),
    }
    for name, call in calls.items():
        assert canonical(call(file)) == canonical(call(data)), name
