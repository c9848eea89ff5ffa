"""A running `freeway serve` on a loopback port, for the API tests (tests/serve/)."""

import http.client
import json
import os
import signal
import subprocess
import time


class Server:
    """`freeway serve --port 0 ARGS...`: started, its URL read from its first line."""

    def __init__(self, freeway, args, env=None):
        self.proc = subprocess.Popen([freeway, "serve", "--port", "0", *args], stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, text=True, env=env)
        line = self.proc.stdout.readline()
        if not line.startswith("freeway serve: http://"):
            self.proc.kill()
            raise RuntimeError("freeway serve did not start: " + line + self.proc.stderr.read())
        self.url = line.split()[-1]
        hostport = self.url[len("http://"):].rstrip("/")
        self.host, port = hostport.rsplit(":", 1)
        self.port = int(port)

    def request(self, method, target, body=None, headers=None, raw=False):
        """(status, headers, parsed JSON or bytes). `target` is sent as written."""
        conn = http.client.HTTPConnection(self.host, self.port, timeout=120)
        h = dict(headers or {})
        data = None
        if body is not None:
            data = body if isinstance(body, (bytes, str)) else json.dumps(body)
            if isinstance(data, str):
                data = data.encode()
            h.setdefault("Content-Type", "application/json")
        conn.putrequest(method, target, skip_host="Host" in h, skip_accept_encoding=True)
        for k, v in h.items():
            conn.putheader(k, v)
        if data is not None:
            conn.putheader("Content-Length", str(len(data)))
        conn.endheaders()
        if data is not None:
            conn.send(data)
        res = conn.getresponse()
        payload = res.read()
        conn.close()
        if raw:
            return res.status, dict(res.getheaders()), payload
        try:
            return res.status, dict(res.getheaders()), json.loads(payload)
        except ValueError:
            return res.status, dict(res.getheaders()), payload

    def stop(self):
        """SIGTERM; returns the exit code."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        return self.proc.returncode


def strip_times(doc):
    """A plan or run JSON without its wall-clock measurements."""
    doc = json.loads(json.dumps(doc))
    plan = doc.get("plan") if doc.get("format") == "freeway/run@1" else doc
    if isinstance(plan, dict) and isinstance(plan.get("stats"), dict):
        plan["stats"].pop("preprocess_ms", None)
        plan["stats"].pop("query_ms", None)
    return doc


def wait_for(predicate, seconds=10.0):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.05)
    return False


def environment():
    return dict(os.environ)
