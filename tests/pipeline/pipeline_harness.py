"""Launches the real arches executables on ipc:// endpoints in a private temp dir, and kills
every child it started when a test ends (or fails). Shared by the pipeline tests."""
import os
import shutil
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time
import unittest


def env_path(name):
    value = os.environ.get(name)
    if not value:
        raise RuntimeError(f"{name} is not set (ctest sets it; see tests/pipeline/CMakeLists.txt)")
    return value


BUILD = os.environ.get("ARCHES_BUILD_DIR", "")
if BUILD:
    sys.path.insert(0, os.path.join(BUILD, "python"))


class Pipeline:
    """One isolated set of endpoints and files; start_* return Popen objects."""

    def __init__(self, test_name):
        self.generator = env_path("ARCHES_GENERATOR")
        self.analyzer = env_path("ARCHES_ANALYZER")
        self.store = env_path("ARCHES_STORE")
        self.dir = tempfile.mkdtemp(prefix=f"arches-{test_name}-")
        self.db = os.path.join(self.dir, "arches.db")
        self.results = self.endpoint("results")
        self.control = self.endpoint("control")
        self.children = []

    def endpoint(self, name):
        return f"ipc://{self.dir}/{name}"

    def log(self, name):
        return os.path.join(self.dir, name + ".log")

    def spawn(self, name, argv):
        with open(self.log(name), "ab") as out:  # the child keeps its own descriptor
            proc = subprocess.Popen(argv, stdout=out, stderr=subprocess.STDOUT, cwd=self.dir)
        proc.log_name = name
        self.children.append(proc)
        return proc

    def start_store(self, *extra, name="store"):
        # Short batches and resend delays keep the tests quick; a test may override them.
        defaults = [] if "--batch-ms" in extra else ["--batch-ms", "50"]
        return self.spawn(name, [self.store, "serve", "--db", self.db, "--results", self.results,
                                 "--control", self.control, "--resend-after-ms", "1000", *defaults, *extra])

    def start_worker(self, name, *inputs, extra=()):
        argv = [self.analyzer, "worker", "--results", self.results, "--name", name]
        for endpoint in inputs:
            argv += ["--input", endpoint]
        return self.spawn(name, argv + list(extra))

    def feed(self, inputs, work, stream_id, name="feed", timeout=60):
        argv = [self.store, "feed", "--bind", work, "--control", self.control,
                "--stream-id", stream_id, "--timeout", str(timeout)]
        for path in inputs:
            argv += ["-i", path]
        return self.spawn(name, argv)

    def replay(self, work, *extra, name="replay"):
        return self.spawn(name, [self.store, "replay", "--db", self.db, "--bind", work,
                                 "--control", self.control, "--timeout", "60", *extra])

    def generate_shaken(self, path, seed, n=200, cycles=6):
        # Few, cheap cycles with a capped drop-and-roll: the pipeline needs real bridges, not
        # converged packings, and the cost must not depend on the generator's convergence.
        subprocess.run([self.generator, "shake", "--n", str(n), "--lx", "4", "--ly", "4",
                        "--cycles", str(cycles), "--sample-every", "1", "--mc-sweeps", "30",
                        "-A", "0.1", "--drop-max-sweeps", "300", "--seed", str(seed), "-o", path],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=self.dir)
        return path

    def generate_sequential(self, path, seed, n=300, side=4):
        subprocess.run([self.generator, "sequential", "--n", str(n), "--lx", str(side), "--ly", str(side),
                        "--seed", str(seed), "-o", path],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=self.dir)
        return path

    def wait(self, proc, timeout=60):
        try:
            return proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            raise AssertionError(f"{proc.log_name} did not finish in {timeout} s:\n" + self.read_log(proc.log_name))

    def read_log(self, name):
        with open(self.log(name), errors="replace") as f:
            return f.read()

    def query(self, sql, params=()):
        con = sqlite3.connect(f"file:{self.db}?mode=ro", uri=True, timeout=10)
        try:
            return con.execute(sql, params).fetchall()
        finally:
            con.close()

    def wait_for(self, predicate, timeout=120, what="condition"):
        # A hang guard, not a speed limit: the conditions waited for take longer the busier the
        # machine, and a test must not fail for that.
        deadline = time.time() + timeout
        while time.time() < deadline:
            try:
                if predicate():
                    return
            except sqlite3.Error:
                pass
            time.sleep(0.02)
        raise AssertionError(f"timed out waiting for {what}")

    def stop(self, proc, sig=signal.SIGTERM, timeout=20):
        if proc.poll() is None:
            proc.send_signal(sig)
        return self.wait(proc, timeout)

    def close(self, keep=False):
        for proc in self.children:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
        if not keep:
            shutil.rmtree(self.dir, ignore_errors=True)


class PipelineTest(unittest.TestCase):
    def setUp(self):
        self.p = Pipeline(self._testMethodName)

    def tearDown(self):
        # ARCHES_KEEP_TEST_DIRS=1 keeps logs and databases for a post-mortem.
        self.p.close(keep=os.environ.get("ARCHES_KEEP_TEST_DIRS") == "1")


def read_delimited(path):
    """The configurations of a length-delimited file, as arches.v1.Configuration messages."""
    from arches.v1 import configuration_pb2
    from google.protobuf.internal.decoder import _DecodeVarint32
    with open(path, "rb") as f:
        data = f.read()
    out, pos = [], 0
    while pos < len(data):
        size, pos = _DecodeVarint32(data, pos)
        msg = configuration_pb2.Configuration()
        msg.ParseFromString(data[pos:pos + size])
        out.append(msg)
        pos += size
    return out


def write_delimited(path, messages):
    from google.protobuf.internal.encoder import _VarintBytes
    with open(path, "wb") as f:
        for m in messages:
            b = m.SerializeToString()
            f.write(_VarintBytes(len(b)))
            f.write(b)
