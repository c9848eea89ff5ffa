"""The JSON API of `freeway serve`, against the real server on a loopback port: every
endpoint, the error answers and the refusals, and the answers equal to the command line's
(`freeway plan`, `freeway run`, `freeway validate`, `freeway methods`).

Usage: test_api.py FREEWAY SCENARIO_DIR FIXTURE_DIR SWEEP_DIR WORK_DIR
"""

import glob
import json
import os
import shutil
import subprocess
import sys
import threading
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from serve_support import Server, strip_times  # noqa: E402

FREEWAY, SCENARIOS, FIXTURES, SWEEP, WORK = sys.argv[1:6]
del sys.argv[1:6]
BUNDLED = sorted(p for p in glob.glob(os.path.join(SCENARIOS, "*.json")) + glob.glob(os.path.join(SCENARIOS, "moving", "*.json"))
                 if not p.endswith(".schema.json"))
SERVER = None
SWEEP_NAME = os.path.basename(os.path.normpath(SWEEP))


def cli(*args, ok=(0, 1)):
    p = subprocess.run([FREEWAY, *args], capture_output=True, text=True)
    if p.returncode not in ok:
        raise AssertionError(f"freeway {' '.join(args)} exited {p.returncode}: {p.stderr}")
    return p


def load(path):
    with open(path) as f:
        return json.load(f)


def setUpModule():
    global SERVER
    os.makedirs(WORK, exist_ok=True)
    # A symlink inside the served sweep folder that leads out of it.
    link = os.path.join(SWEEP, "outside.json")
    if not os.path.islink(link):
        os.symlink(os.path.abspath(os.path.join(SCENARIOS, "maze.json")), link)
    SERVER = Server(FREEWAY, ["--jobs", "1", os.path.join(SCENARIOS, "maze.json"), SWEEP])


def tearDownModule():
    code = SERVER.stop()
    if code != 0:
        raise AssertionError(f"freeway serve exited {code} on SIGTERM: {SERVER.proc.stderr.read()}")


class Page(unittest.TestCase):
    def test_page_and_assets(self):
        status, headers, body = SERVER.request("GET", "/", raw=True)
        self.assertEqual(status, 200)
        self.assertTrue(headers["Content-Type"].startswith("text/html"))
        self.assertIn(b'<script src="app.js">', body)
        for name, kind in [("app.js", "text/javascript"), ("geometry.js", "text/javascript"), ("style.css", "text/css")]:
            status, headers, body = SERVER.request("GET", "/" + name, raw=True)
            self.assertEqual(status, 200, name)
            self.assertTrue(headers["Content-Type"].startswith(kind), name)
        # Nothing from the network: the page names no other host.
        for name in ["", "app.js", "geometry.js", "style.css"]:
            _, _, body = SERVER.request("GET", "/" + name, raw=True)
            self.assertNotRegex(body.decode(), r"(src|href)=\"(https?:)?//", name)

    def test_unknown_path_is_a_json_404(self):
        status, _, body = SERVER.request("GET", "/nothing/here")
        self.assertEqual(status, 404)
        self.assertIn("no such page", body["error"])


class Methods(unittest.TestCase):
    def test_methods_are_freeway_methods(self):
        status, _, body = SERVER.request("GET", "/api/methods")
        self.assertEqual(status, 200)
        text = cli("methods").stdout
        names = [line.split(" - ")[0] for line in text.splitlines() if not line.startswith(" ")]
        self.assertEqual([p["name"] for p in body["planners"]], names)
        # Each planner's parameters, in the order `freeway methods` lists them.
        listed, current = {}, None
        for line in text.splitlines():
            if not line.startswith(" "):
                current = line.split(" - ")[0]
                listed[current] = []
            else:
                listed[current].append(line.split()[0])
        for p in body["planners"]:
            self.assertEqual([q["name"] for q in p["params"]], listed[p["name"]], p["name"])
        cso = next(p for p in body["planners"] if p["name"] == "cso")
        margin = next(q for q in cso["params"] if q["name"] == "margin")
        self.assertEqual(margin["kind"], "number")
        self.assertEqual(margin["unit"], "m")
        self.assertEqual(margin["flag"], "--margin")
        search = next(q for q in cso["params"] if q["name"] == "search")
        self.assertEqual(search["kind"], "choice")
        self.assertIn("astar", search["choices"])


class Scenarios(unittest.TestCase):
    def test_list(self):
        status, _, body = SERVER.request("GET", "/api/scenarios")
        self.assertEqual(status, 200)
        bundled = [s for s in body["scenarios"] if s["source"] == "bundled"]
        self.assertEqual(sorted(s["name"] for s in bundled),
                         sorted(load(p)["name"] for p in BUNDLED))
        files = [s for s in body["scenarios"] if s["source"] != "bundled"]
        self.assertEqual([(s["id"], s["name"]) for s in files], [("file/0", "maze")])
        self.assertEqual([s["name"] for s in body["sweeps"]], [SWEEP_NAME])

    def test_open_bundled_and_given(self):
        for path in BUNDLED:
            stem = os.path.splitext(os.path.basename(path))[0]
            status, _, body = SERVER.request("GET", "/api/scenarios/bundled/" + stem)
            self.assertEqual(status, 200, stem)
            self.assertEqual(body["scenario"], load(path), stem)
            self.assertEqual(body["issues"], [], stem)
        status, _, body = SERVER.request("GET", "/api/scenarios/file/0")
        self.assertEqual(body["scenario"], load(os.path.join(SCENARIOS, "maze.json")))
        status, _, body = SERVER.request("GET", "/api/scenarios/file/1")
        self.assertEqual(status, 404)


class Validate(unittest.TestCase):
    def test_valid_scenarios_have_the_cli_summary(self):
        for path in BUNDLED:
            status, _, body = SERVER.request("POST", "/api/validate", load(path))
            self.assertEqual(status, 200)
            self.assertTrue(body["ok"], path)
            line = cli("validate", path).stdout.strip()
            self.assertEqual(line, path + ": ok: " + body["summary"])

    def test_issues_are_the_loaders(self):
        checked = 0
        for path in sorted(glob.glob(os.path.join(FIXTURES, "bad", "*.json"))):
            with open(path, "rb") as f:
                text = f.read()
            try:
                doc = json.loads(text)
            except ValueError:
                continue  # not JSON: the malformed-body test covers these
            if "map" in doc:
                continue  # relative map paths name the fixture's folder
            status, _, body = SERVER.request("POST", "/api/validate", text)  # the file as written
            if status == 400:
                self.assertIn("malformed JSON", body["error"], path)  # e.g. a duplicate key
                continue
            self.assertEqual(status, 200, path)
            self.assertFalse(body["ok"], path)
            expected = []
            for line in cli("validate", path, ok=(2,)).stderr.splitlines():
                rest = line[len(path) + 2:]
                expected.append(rest.split(": ", 1) if rest.startswith("/") else ["", rest])
            got = [[i["pointer"], i["reason"]] for i in body["issues"]]
            self.assertEqual(got, expected, path)
            checked += 1
        self.assertGreater(checked, 5)


class Plan(unittest.TestCase):
    def test_plan_equals_freeway_plan_for_every_bundled_scenario(self):
        for path in BUNDLED:
            doc = load(path)
            t0 = time.monotonic()
            status, headers, body = SERVER.request("POST", "/api/plan", {"scenario": doc, "options": {}})
            ms = 1000 * (time.monotonic() - t0)
            self.assertEqual(status, 200, path)
            server_ms = headers.get("Server-Timing", "").replace("plan;dur=", "")
            print(f"plan latency {doc['name']}: {ms:.1f} ms round trip, {float(server_ms):.1f} ms planning",
                  file=sys.stderr)
            expected = json.loads(cli("plan", path).stdout)
            self.assertEqual(strip_times(body), strip_times(expected), path)
            # Re-planning after an edit of the query (the page's drag of the goal): the
            # planner keeps the preprocessed world.
            moved = json.loads(json.dumps(doc))
            moved["goal"][0] = moved["goal"][0] - 1e-3
            t0 = time.monotonic()
            status, headers, _ = SERVER.request("POST", "/api/plan", {"scenario": moved, "options": {"geometry": True}})
            ms = 1000 * (time.monotonic() - t0)
            self.assertEqual(status, 200, path)
            server_ms = headers.get("Server-Timing", "").replace("plan;dur=", "")
            print(f"re-plan latency {doc['name']}: {ms:.1f} ms round trip, {float(server_ms):.1f} ms planning",
                  file=sys.stderr)

    def test_plan_with_options_equals_freeway_plan_with_flags(self):
        path = os.path.join(SCENARIOS, "narrow-gap.json")
        options = {"method": "cso", "geometry": True, "alternatives": 3, "margin": 0.05, "search": "dijkstra"}
        status, _, body = SERVER.request("POST", "/api/plan", {"scenario": load(path), "options": options})
        self.assertEqual(status, 200)
        expected = json.loads(cli("plan", path, "--method", "cso", "--geometry", "--alternatives", "3", "--margin",
                                  "0.05", "--search", "dijkstra").stdout)
        self.assertEqual(strip_times(body), strip_times(expected))
        self.assertIn("geometry", body)
        for method in ["ep", "grid"]:
            status, _, body = SERVER.request("POST", "/api/plan", {"scenario": load(path), "options": {"method": method}})
            self.assertEqual(status, 200, method)
            self.assertEqual(strip_times(body), strip_times(json.loads(cli("plan", path, "--method", method).stdout)))

    def test_a_planner_limit_is_an_answer(self):
        path = os.path.join(SCENARIOS, "maze.json")
        status, _, body = SERVER.request("POST", "/api/plan", {"scenario": load(path), "options": {"node_budget": 1}})
        self.assertEqual(status, 200)
        self.assertEqual(body["status"], "timeout")
        self.assertIn("node budget", body["message"])

    def test_bad_requests(self):
        doc = load(os.path.join(SCENARIOS, "maze.json"))
        status, _, body = SERVER.request("POST", "/api/plan", b'{"scenario": {"name": 1,}')
        self.assertEqual(status, 400)
        self.assertIn("malformed JSON", body["error"])
        self.assertEqual(body["line"], 1)
        self.assertIn("column", body)
        broken = json.loads(json.dumps(doc))
        broken["obstacles"][0] = {"name": "flat", "polygon": [[0, 0], [1, 1]]}
        status, _, body = SERVER.request("POST", "/api/plan", {"scenario": broken})
        self.assertEqual(status, 400)
        self.assertEqual(body["error"], "invalid scenario")
        self.assertTrue(any(i["pointer"].startswith("/scenario/obstacles/0/polygon") for i in body["issues"]), body)
        status, _, body = SERVER.request("POST", "/api/plan", {"scenario": doc, "options": {"margin": -1}})
        self.assertEqual(status, 400)
        self.assertIn("margin", body["error"])
        status, _, body = SERVER.request("POST", "/api/plan", {"scenario": doc, "options": {"method": "csoo"}})
        self.assertEqual(status, 400)
        self.assertIn('did you mean "cso"', body["error"])
        self.assertEqual(body["pointer"], "/options/method")
        status, _, body = SERVER.request("POST", "/api/plan", {"scenario": doc, "options": {"method": "exec"}})
        self.assertEqual(status, 400)
        self.assertIn("not served", body["error"])
        status, _, body = SERVER.request("POST", "/api/plan", {"scenario": doc, "options": {"margin": [1]}})
        self.assertEqual(status, 400)
        self.assertEqual(body["pointer"], "/options/margin")
        with_map = dict(doc, map={"movingai": "/etc/passwd"})
        status, _, body = SERVER.request("POST", "/api/plan", {"scenario": with_map})
        self.assertEqual(status, 400)
        self.assertEqual(body["pointer"], "/scenario/map")
        status, _, body = SERVER.request("POST", "/api/validate", with_map)
        self.assertEqual(status, 400)
        self.assertEqual(body["pointer"], "/map")
        status, _, body = SERVER.request("POST", "/api/plan", {"scenario": doc, "extra": 1})
        self.assertEqual(status, 400)
        self.assertEqual(body["pointer"], "/extra")
        status, _, body = SERVER.request("POST", "/api/plan", {"scenario": doc}, headers={"Content-Type": "text/plain"})
        self.assertEqual(status, 415)

    def test_body_over_the_limit_is_413(self):
        status, _, body = SERVER.request("POST", "/api/plan", b"[" + b"0," * (3 << 20) + b"0]")
        self.assertEqual(status, 413)
        self.assertIn("too large", body["error"])

    def test_a_planner_exception_is_an_answer(self):
        # A grid too fine for memory: the planner throws, the server answers.
        doc = load(os.path.join(SCENARIOS, "open-space.json"))
        doc["bounds"] = [0, 0, 1e5, 1e5]
        doc["goal"] = [9e4, 9e4, 0]
        status, _, body = SERVER.request("POST", "/api/plan", {"scenario": doc,
                                                                "options": {"method": "grid", "resolution": 1e-3}})
        self.assertIn(status, (200, 422), body)
        if status == 422:
            self.assertIn("cannot plan", body["error"])
        status, _, _ = SERVER.request("GET", "/api/methods")
        self.assertEqual(status, 200)

    def test_a_busy_server_answers_503(self):
        doc = load(os.path.join(SCENARIOS, "maze.json"))
        methods = [p["name"] for p in SERVER.request("GET", "/api/methods")[2]["planners"]]
        self.assertIn("ompl-rrtstar", methods, "the OMPL planners (libompl-dev) are needed for a slow request")
        slow = {"scenario": doc, "options": {"method": "ompl-rrtstar", "time_limit": 2}}
        answers = []
        t = threading.Thread(target=lambda: answers.append(SERVER.request("POST", "/api/plan", slow)[0]))
        t.start()
        time.sleep(0.5)
        status, headers, body = SERVER.request("POST", "/api/plan", {"scenario": doc})
        t.join()
        self.assertEqual(status, 503)
        self.assertIn("busy", body["error"])
        self.assertEqual(headers.get("Retry-After"), "1")
        self.assertEqual(answers, [200])


class Run(unittest.TestCase):
    def test_run_equals_freeway_run(self):
        path = os.path.join(SCENARIOS, "narrow-gap.json")
        options = {"margin": 0.05}
        status, _, body = SERVER.request("POST", "/api/run", {"scenario": load(path), "options": options})
        self.assertEqual(status, 200)
        csv = os.path.join(WORK, "narrow-gap.csv")
        expected = json.loads(cli("run", path, "--margin", "0.05", "--trajectory", csv).stdout)
        trajectory = body.pop("trajectory")
        pictures = body.pop("pictures")
        self.assertEqual(strip_times(body), strip_times(expected))
        with open(csv) as f:
            lines = f.read().splitlines()
        self.assertEqual(",".join(trajectory["columns"]), lines[0])
        self.assertEqual(len(trajectory["rows"]), len(lines) - 1)
        for row, line in zip(trajectory["rows"][::50], lines[1::50]):
            for a, b in zip(row, line.split(",")):
                self.assertAlmostEqual(a, float(b), delta=1e-9 * max(1.0, abs(a)))
        status, headers, png = SERVER.request("GET", pictures["still"], raw=True)
        self.assertEqual(status, 200)
        self.assertEqual(headers["Content-Type"], "image/png")
        self.assertEqual(png[:8], b"\x89PNG\r\n\x1a\n")
        status, headers, mp4 = SERVER.request("GET", pictures["video"], raw=True)
        self.assertEqual(status, 200)
        self.assertEqual(headers["Content-Type"], "video/mp4")
        self.assertEqual(mp4[4:8], b"ftyp")
        status, _, _ = SERVER.request("GET", "/api/runs/r999/still.png")
        self.assertEqual(status, 404)

    def test_no_path_is_a_failed_run(self):
        path = os.path.join(SCENARIOS, "unreachable.json")
        status, _, body = SERVER.request("POST", "/api/run", {"scenario": load(path)})
        self.assertEqual(status, 200)
        self.assertNotIn("trajectory", body)
        self.assertEqual(strip_times(body), strip_times(json.loads(cli("run", path).stdout)))


class Sweeps(unittest.TestCase):
    def test_results_are_the_recorded_runs(self):
        status, _, body = SERVER.request("GET", f"/api/sweeps/{SWEEP_NAME}/results")
        self.assertEqual(status, 200)
        with open(os.path.join(SWEEP, "results.jsonl")) as f:
            lines = [json.loads(line) for line in f if line.strip()]
        self.assertEqual(len(body["records"]), len(lines))
        self.assertEqual(sorted(r["id"] for r in body["records"]), sorted(r["id"] for r in lines))
        by_id = {r["id"]: r for r in lines}
        for r in body["records"]:
            self.assertEqual(r, by_id[r["id"]])
        self.assertEqual(body["problems"], [])

    def test_a_run_opens_with_its_scenario(self):
        _, _, body = SERVER.request("GET", f"/api/sweeps/{SWEEP_NAME}/results")
        kinds = set()
        for r in body["records"]:
            status, _, run = SERVER.request("GET", f"/api/sweeps/{SWEEP_NAME}/runs/{r['id']}")
            self.assertEqual(status, 200)
            self.assertEqual(run["record"], r)
            self.assertEqual(run["scenario"]["name"], r["scenario"], run.get("scenario_error"))
            kinds.add(r["origin"].startswith("generator "))
            # The viewer re-plans the recorded scenario: it is one the loader accepts.
            status, _, check = SERVER.request("POST", "/api/validate", run["scenario"])
            self.assertTrue(check["ok"], check)
        self.assertEqual(kinds, {True, False})
        status, _, _ = SERVER.request("GET", f"/api/sweeps/{SWEEP_NAME}/runs/0123456789abcdef")
        self.assertEqual(status, 404)
        status, _, _ = SERVER.request("GET", "/api/sweeps/nosuch/results")
        self.assertEqual(status, 404)

    def test_files_of_the_folder(self):
        status, headers, body = SERVER.request("GET", f"/sweeps/{SWEEP_NAME}/report.html", raw=True)
        self.assertEqual(status, 200)
        self.assertTrue(headers["Content-Type"].startswith("text/html"))
        with open(os.path.join(SWEEP, "report.html"), "rb") as f:
            self.assertEqual(body, f.read())
        status, _, _ = SERVER.request("GET", f"/sweeps/{SWEEP_NAME}/summary.csv", raw=True)
        self.assertEqual(status, 200)

    def test_refusals(self):
        refused = [
            f"/sweeps/{SWEEP_NAME}/../../../../etc/passwd",
            f"/sweeps/{SWEEP_NAME}/%2e%2e/%2e%2e/%2e%2e/etc/passwd",
            f"/sweeps/{SWEEP_NAME}/%2E%2E%2Fsweep.json",
            f"/sweeps/{SWEEP_NAME}/..%2f..%2fetc%2fpasswd",
            f"/sweeps/{SWEEP_NAME}//etc/passwd",
            f"/sweeps/{SWEEP_NAME}/./report.html",
            f"/sweeps/{SWEEP_NAME}/outside.json",
            f"/sweeps/{SWEEP_NAME}/a%5c..%5creport.html",
            f"/sweeps/{SWEEP_NAME}/report.html%00.png",
        ]
        for target in refused:
            status, _, body = SERVER.request("GET", target)
            self.assertIn(status, (400, 403, 404), target)
            self.assertNotIn(b"root:", body if isinstance(body, bytes) else json.dumps(body).encode(), target)
            if status != 404:
                self.assertIn("error", body, target)
        status, _, body = SERVER.request("GET", f"/sweeps/{SWEEP_NAME}/outside.json")
        self.assertEqual(status, 403)
        self.assertIn("out of the served folder", body["error"])
        for target in ["/etc/passwd", "/../etc/passwd", "/%2e%2e/etc/passwd", "/api/scenarios/file/..%2f..%2fx",
                       "/sweeps/nosuch/report.html"]:
            status, _, _ = SERVER.request("GET", target)
            self.assertIn(status, (400, 403, 404), target)

    def test_host_header_must_name_the_server(self):
        status, _, body = SERVER.request("GET", "/api/methods", headers={"Host": "evil.example:80"})
        self.assertEqual(status, 403)
        status, _, _ = SERVER.request("GET", "/api/methods", headers={"Host": f"localhost:{SERVER.port}"})
        self.assertEqual(status, 200)


class CommandLine(unittest.TestCase):
    def test_binds_to_loopback_by_default(self):
        self.assertTrue(SERVER.url.startswith("http://127.0.0.1:"), SERVER.url)

    def test_bad_arguments(self):
        p = subprocess.run([FREEWAY, "serve", "--port", "0", os.path.join(WORK, "no-such.json")],
                           capture_output=True, text=True, timeout=30)
        self.assertEqual(p.returncode, 2)
        self.assertIn("no-such.json", p.stderr)
        p = subprocess.run([FREEWAY, "serve", "--port", "0", SCENARIOS], capture_output=True, text=True, timeout=30)
        self.assertEqual(p.returncode, 2)
        self.assertIn("not a sweep folder", p.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
