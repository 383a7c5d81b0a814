"""The tools against a remote server (ParaView's client-server mode): a local pvserver started
here for each client (free port, always killed); ligament_build_atlas.py --server gives the
same models as in the builtin session; ligament_model_patient.py --server localhost:PORT on
the shipped demo cohort (Data/demo/cohort: an atlas from 5 right training forearms, the
held-out subj018 right, ligaments CB and AB) against the same run in the builtin session:
the same files, the same ligament count, the same metrics and landmarks within tolerance, no
temporary files left. Then a bad input (a corrupt atlas model) gives the same clear message and
exit status 1 remote and builtin, and in this process, connected to a pvserver, the reader's
message comes back through LigamentError (the plugin proxies' ErrorText where the plugin has
it, else the server's forwarded error message). Run by CTest under pvpython."""

import contextlib
import csv
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

from ligament_testing import check
from pipeline_testing import FAST_ATLAS, leftovers, read_csv_landmarks, run_tool

import ligament_modeling as lm
from ligament_modeling.pipeline import child_environment

DEMO = os.path.join(lm.project_root(), "Data", "demo", "cohort")
TRAINING = ("subj001", "subj002", "subj007", "subj008", "subj009")
PATIENT = "subj018"
LIGAMENTS = ["CB", "AB"]
# builtin and remote run the same filters on the same inputs; the fits use several threads,
# so allow for the last digits of the written values
TOL_MM = 1e-3
SERVER_START_S = 60
TOOL_TIMEOUT_S = 420


def free_port():
    s = socket.socket()
    s.bind(("localhost", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def stop(proc):
    """End the pvserver we started (its own process group), whatever state it is in."""
    if proc.poll() is not None:
        return
    for sig, wait in ((signal.SIGTERM, 10), (signal.SIGKILL, 10)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(timeout=wait)
            return
        except subprocess.TimeoutExpired:
            continue


@contextlib.contextmanager
def pvserver(log_path):
    """A pvserver on a free local port (one client: it exits when that client disconnects);
    yields its port once it accepts connections. Always stopped on the way out."""
    exe = os.environ.get("LIGAMENT_PVSERVER") or shutil.which("pvserver") or "pvserver"
    port = free_port()
    log = open(log_path, "w")
    proc = subprocess.Popen([exe, "--server-port=%d" % port, "--force-offscreen-rendering"],
                            stdout=log, stderr=subprocess.STDOUT, env=child_environment(),
                            start_new_session=True)
    try:
        deadline = time.time() + SERVER_START_S
        while True:
            with open(log_path) as f:
                if "Accepting connection" in f.read():
                    break
            if proc.poll() is not None:
                raise AssertionError("pvserver exited with %s before accepting connections: %s"
                                     % (proc.returncode, open(log_path).read()))
            if time.time() > deadline:
                raise AssertionError("pvserver did not accept connections within %d s"
                                     % SERVER_START_S)
            time.sleep(0.2)
        print("pvserver pid %d on port %d" % (proc.pid, port), flush=True)
        yield port
    finally:
        stop(proc)
        log.close()


def metrics(folder):
    with open(os.path.join(folder, "metrics.csv")) as f:
        return {r["ligament"]: r for r in csv.DictReader(f)}


def as_number(v):
    try:
        return float(v)
    except ValueError:
        return None


def compare_runs(builtin, remote):
    files_b, files_r = sorted(os.listdir(builtin)), sorted(os.listdir(remote))
    check(files_b == files_r, "the same files remote and builtin: %s vs %s" % (files_r, files_b))
    for lig in LIGAMENTS:
        for suffix in ("_sheet.vtp", "_solid.vtp", "_tets.vtu", ".feb", ".inp"):
            path = os.path.join(remote, lig + suffix)
            check(os.path.isfile(path) and os.path.getsize(path) > 0, "remote wrote %s" % path)
    mb, mr = metrics(builtin), metrics(remote)
    check(sorted(mr) == sorted(LIGAMENTS), "remote metrics: ligaments %s" % sorted(mr))
    worst = 0.0
    for lig in LIGAMENTS:
        check(mr[lig]["status"] == "ok", "remote %s status %s: %s"
              % (lig, mr[lig]["status"], mr[lig]["note"]))
        for key, vb in mb[lig].items():
            nb, nr = as_number(vb), as_number(mr[lig][key])
            if nb is None:
                check(vb == mr[lig][key], "%s %s: %r remote, %r builtin"
                      % (lig, key, mr[lig][key], vb))
                continue
            check(nr is not None, "%s %s: %r remote" % (lig, key, mr[lig][key]))
            tol = TOL_MM * max(1.0, abs(nb))
            if key == "tetrahedra":
                tol = max(2.0, 0.01 * nb)   # TetGen on points equal to the last digits
            worst = max(worst, abs(nr - nb) / max(1.0, abs(nb)))
            check(abs(nr - nb) <= tol, "%s %s: %g remote, %g builtin" % (lig, key, nr, nb))
    print("metrics.csv: %d ligaments, remote = builtin (largest relative difference %.2g)"
          % (len(mr), worst))
    lb, lr = read_csv_landmarks(os.path.join(builtin, "landmarks.csv")), \
        read_csv_landmarks(os.path.join(remote, "landmarks.csv"))
    check(sorted(lb) == sorted(lr), "landmark labels")
    d = max(float(abs(lb[k][0] - lr[k][0]).max()) for k in lb)
    check(d <= TOL_MM, "landmarks remote vs builtin: up to %g mm" % d)
    print("landmarks.csv: %d landmarks, remote = builtin within %.2g mm" % (len(lr), d))
    check(not leftovers(os.path.dirname(remote)), "no temporary files: %s"
          % leftovers(os.path.dirname(remote)))


def compare_atlases(builtin, remote):
    with open(os.path.join(builtin, "atlas.json")) as f:
        mb = json.load(f)["models"]
    with open(os.path.join(remote, "atlas.json")) as f:
        mr = json.load(f)["models"]
    check(sorted(mb) == sorted(mr), "atlas bones %s vs %s" % (sorted(mr), sorted(mb)))
    for bone in mb:
        for side in mb[bone]:
            b, r = mb[bone][side], mr[bone][side]
            check(r["vertices"] == b["vertices"] and r["landmarks"] == b["landmarks"]
                  and r["mirror"] == b["mirror"], "%s %s model: vertices, landmarks" % (side, bone))
            check(len(r["variance_mm2"]) == len(b["variance_mm2"]) and all(
                abs(x - y) <= TOL_MM * max(1.0, abs(y))
                for x, y in zip(r["variance_mm2"], b["variance_mm2"])),
                "%s %s model variances remote %s, builtin %s"
                % (side, bone, r["variance_mm2"][:3], b["variance_mm2"][:3]))
            if not b["mirror"]:
                path = os.path.join(remote, b["file"])
                check(os.path.getsize(path) > 0, "remote wrote %s" % path)
    print("atlas: %d bones, remote = builtin" % len(mr))


def patient_args(atlas, out):
    return ["--atlas", atlas, "--side", "right", "--ligaments", ",".join(LIGAMENTS),
            "--bone", "radius=" + os.path.join(DEMO, "heldout", PATIENT + "_R_radius.vtp"),
            "--bone", "ulna=" + os.path.join(DEMO, "heldout", PATIENT + "_R_ulna.vtp"),
            "--output", out]


def main():
    tmp = tempfile.mkdtemp(prefix="remote_server_")
    training = os.path.join(tmp, "training")
    os.makedirs(training)
    for s in TRAINING:
        for bone in ("radius", "ulna"):
            for name in ("%s_R_%s.vtp" % (s, bone), "%s_R_%s_landmarks.csv" % (s, bone)):
                os.symlink(os.path.join(DEMO, "training", name), os.path.join(training, name))
    atlas = os.path.join(tmp, "atlas")
    rc, _, _ = run_tool("ligament_build_atlas.py", ["--training", training, "--output", atlas]
                        + FAST_ATLAS, timeout=TOOL_TIMEOUT_S)
    check(rc == 0, "atlas built (exit %s)" % rc)
    # the same atlas built on a pvserver: the same models
    remote_atlas = os.path.join(tmp, "atlas_remote")
    with pvserver(os.path.join(tmp, "pvserver_atlas.log")) as port:
        rc, stdout, _ = run_tool("ligament_build_atlas.py",
                                 ["--training", training, "--output", remote_atlas,
                                  "--server", "localhost:%d" % port] + FAST_ATLAS,
                                 timeout=TOOL_TIMEOUT_S)
    check(rc == 0 and "on the pvserver localhost:%d" % port in stdout,
          "atlas built on the pvserver (exit %s)" % rc)
    compare_atlases(atlas, remote_atlas)

    out = os.path.join(tmp, "out")
    t0 = time.time()
    rc, _, _ = run_tool("ligament_model_patient.py", patient_args(atlas, os.path.join(out, "builtin")),
                        timeout=TOOL_TIMEOUT_S)
    check(rc == 0, "builtin patient run (exit %s)" % rc)
    t_builtin = time.time() - t0
    t0 = time.time()
    with pvserver(os.path.join(tmp, "pvserver.log")) as port:
        rc, stdout, _ = run_tool("ligament_model_patient.py",
                                 patient_args(atlas, os.path.join(out, "remote"))
                                 + ["--server", "localhost:%d" % port], timeout=TOOL_TIMEOUT_S)
    check(rc == 0, "remote patient run (exit %s)" % rc)
    check("on the pvserver localhost:%d" % port in stdout, "the tool says where it ran")
    print("patient run: builtin %.1f s, remote %.1f s" % (t_builtin, time.time() - t0))
    compare_runs(os.path.join(out, "builtin"), os.path.join(out, "remote"))

    # Bad input: a corrupt atlas model. The same exit status and message, remote and builtin.
    bad_atlas = os.path.join(tmp, "atlas_bad")
    shutil.copytree(atlas, bad_atlas)
    with open(os.path.join(bad_atlas, "radius_right.h5"), "w") as f:
        f.write("not a shape model\n")
    errors = {}
    rc_b, _, errors["builtin"] = run_tool("ligament_model_patient.py",
                                          patient_args(bad_atlas, os.path.join(out, "bad_b")),
                                          timeout=TOOL_TIMEOUT_S)
    with pvserver(os.path.join(tmp, "pvserver_bad.log")) as port:
        rc_r, _, errors["remote"] = run_tool(
            "ligament_model_patient.py", patient_args(bad_atlas, os.path.join(out, "bad_r"))
            + ["--server", "localhost:%d" % port], timeout=TOOL_TIMEOUT_S)
    check(rc_b == 1 and rc_r == 1, "bad model: exit 1 builtin (%s) and remote (%s)"
          % (rc_b, rc_r))
    line = {k: [l for l in v.splitlines() if l.startswith("[patient] error:")]
            for k, v in errors.items()}
    check(all(len(v) == 1 for v in line.values()), "one error line each: %s" % line)
    check(line["remote"] == line["builtin"], "the same message remote and builtin: %s" % line)
    check("reading the radius model" in line["remote"][0] and "radius_right.h5" in
          line["remote"][0], "the message names the step and the file: %s" % line["remote"][0])
    check(not os.path.exists(os.path.join(out, "bad_r")), "nothing written for the bad input")
    print("bad input: %s" % line["remote"][0])

    # In this process: connected, the library raises the filter's message; ErrorText has it.
    from paraview import simple
    with pvserver(os.path.join(tmp, "pvserver_api.log")) as port:
        check(simple.Connect("localhost", port, timeout=30) is not None, "connected")
        try:
            lm.load_plugin()
            check(lm.is_remote(), "lm.is_remote() once connected")
            reader = simple.ShapeModelReader(FileName=os.path.join(bad_atlas, "radius_right.h5"))
            try:
                lm.fetch(reader, "reading the bad model")
                check(False, "a corrupt model must raise LigamentError")
            except lm.LigamentError as e:
                message = str(e)
            print("remote LigamentError: %s" % message)
            check("radius_right.h5" in message, "the reader's own message: %s" % message)
            text = lm.status_text(reader, "ErrorText")
            if text is None:
                print("note: this plugin has no ErrorText property yet; the message came from "
                      "the server's forwarded error output")
            else:
                check(text and text in message, "ErrorText %r in the message" % text)
                good = simple.ShapeModelReader(FileName=os.path.join(atlas, "radius_right.h5"))
                lm.update(good)
                check(lm.status_text(good, "ErrorText") == "", "ErrorText empty after success")
        finally:
            simple.Disconnect()
    shutil.rmtree(tmp, ignore_errors=True)
    print("PASSED")


if __name__ == "__main__":
    main()
