"""End-to-end tests of the arches pipeline with the real executables: nothing lost (every
configuration stored exactly once, also with an analyzer or the store SIGKILLed mid-run),
nothing let in (bad frames on every socket are rejected, counted, and harm nothing), and
replay under new analysis ids. Run by ctest, one test case per ctest entry."""
import json
import math
import os
import random
import re
import signal
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pipeline_harness import PipelineTest, read_delimited, write_delimited  # noqa: E402


def copies(configs, count, run_id):
    """`count` configurations for one run, cycling through `configs`, sequences 0..count-1."""
    out = []
    for k in range(count):
        c = type(configs[0])()
        c.CopyFrom(configs[k % len(configs)])
        c.run_id = run_id
        c.sequence = k
        c.cycle = k
        out.append(c)
    return out


RESULT_COLUMNS = ("phi_bulk, z_mean_eq1, z_mean_contacts, p_alpha0, p_alpha1, p_alpha2, p_alpha3, "
                  "n_unstabilised, n_bridges, n_stabilised, crystalline_fraction, n_crystalline, largest_crystal, "
                  "q6_global")
BRIDGE_COLUMNS = ("label, size, base_count, members, base, com_x, com_y, com_z, axis_x, axis_y, axis_z, "
                  "theta, inertia, sharpness, string_like, inertia_sum, sharpness_sum")


def same(a, b):
    if isinstance(a, float) or isinstance(b, float):
        if a is None or b is None:
            return a is None and b is None
        return math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-12)
    return a == b


class EndToEnd(PipelineTest):
    def test_end_to_end_two_generators_two_workers(self):
        p = self.p
        store = p.start_store("--exit-after-streams", "2")
        works = [p.endpoint("gen1"), p.endpoint("gen2")]
        for name in ("w1", "w2"):
            p.start_worker(name, *works)
        gens = []
        for i, work in enumerate(works):
            out = os.path.join(p.dir, f"run{i}.pb")
            gens.append((out, p.spawn(f"gen{i}", [
                p.generator, "shake", "--n", "200", "--lx", "4", "--ly", "4", "--cycles", "8",
                "--sample-every", "1", "--mc-sweeps", "30", "-A", "0.1", "--drop-max-sweeps", "300", "--seed", str(i + 1),
                "--run-id", f"e2e-{i}", "-o", out, "--stream", work, "--store-control", p.control])))
        for out, proc in gens:
            self.assertEqual(p.wait(proc), 0, p.read_log(proc.log_name))
        self.assertEqual(p.wait(store), 0, p.read_log("store"))

        analysed = 0
        for i, (out, _) in enumerate(gens):
            configs = read_delimited(out)
            self.assertEqual(len(configs), 8)
            rows = p.query("SELECT c.sequence, COUNT(*) FROM configurations c JOIN configuration_results r "
                           "ON r.config_id = c.config_id WHERE c.run_id = ? GROUP BY c.sequence "
                           "ORDER BY c.sequence", (f"e2e-{i}",))
            self.assertEqual(rows, [(k, 1) for k in range(8)], "every configuration exactly once")
            # The file-mode analyzer on the same configurations gives the same descriptors.
            text = subprocess.run([p.analyzer, "analyze", "-i", out, "--only", "all"], check=True,
                                  capture_output=True, text=True).stdout
            expected = json.loads(text)
            for a in expected:
                seq = int(a["sequence"])
                stored = p.query(f"SELECT {RESULT_COLUMNS} FROM configuration_stats WHERE run_id = ? "
                                 "AND sequence = ?", (f"e2e-{i}", seq))[0]
                want = (a.get("phi_bulk"), a.get("z_mean_eq1"), a.get("z_mean_contacts"),
                        *a.get("p_alpha", [0, 0, 0, 0]), a.get("n_unstabilised", 0), a.get("n_bridges", 0),
                        a.get("n_stabilised", 0), a.get("crystalline_fraction"), a.get("n_crystalline"),
                        a.get("largest_crystal"), a.get("q6_global"))
                self.assertTrue(a.get("crystallinity_defined"), "a 4σ box is wide enough for the cut-off")
                for got, exp in zip(stored, want):
                    self.assertTrue(same(float(got) if isinstance(exp, float) else got, exp),
                                    f"run {i} seq {seq}: stored {stored} vs analyzer {want}")
                bridges = p.query(f"SELECT {BRIDGE_COLUMNS} FROM bridges b JOIN configurations c "
                                  "ON c.config_id = b.config_id WHERE c.run_id = ? AND c.sequence = ? "
                                  "ORDER BY label", (f"e2e-{i}", seq))
                self.assertEqual(len(bridges), len(a.get("bridges", [])))
                for row, b in zip(bridges, a.get("bridges", [])):
                    self.assertEqual(row[1], b.get("size", 0))
                    self.assertEqual(json.loads(row[3]), b.get("members", []))
                    self.assertEqual(json.loads(row[4]), b.get("base", []))
                    if b.get("axis_defined"):
                        self.assertTrue(same(row[11], b.get("theta", 0.0)), f"theta {row[11]} vs {b.get('theta')}")
                        self.assertTrue(same(row[12], b.get("inertia", 0.0)))
                        self.assertTrue(same(row[15], b.get("inertia_sum", 0.0)), f"inertia_sum {row[15]} vs {b}")
                        if b.get("size", 0) > 1:
                            self.assertTrue(same(row[16], b.get("sharpness_sum", 0.0)))
                    self.assertEqual(bool(row[14]), bool(b.get("string_like", False)))
                analysed += 1
        self.assertEqual(analysed, 16)
        self.assertGreater(p.query("SELECT COUNT(*) FROM bridges WHERE size >= 2")[0][0], 0,
                           "shaken packings hold bridges of two or more spheres")
        self.assertEqual(p.query("PRAGMA integrity_check"), [("ok",)])
        # The Python example reads a stored configuration and its bridge table.
        example = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python", "read_store.py")
        shown = subprocess.run(["/usr/bin/python3", example, "--db", p.db, "--run", "e2e-1", "--sequence", "2",
                                "--bindings", os.path.join(os.environ["ARCHES_BUILD_DIR"], "python")],
                               capture_output=True, text=True)
        self.assertEqual(shown.returncode, 0, shown.stderr)
        self.assertIn("configuration e2e-1#2", shown.stdout)
        self.assertIn("largest bridges", shown.stdout)
        # Both export formats for OVITO.
        spheres = p.query("SELECT n_mobile + n_base FROM configurations WHERE run_id = 'e2e-0' AND sequence = 1")[0][0]
        for fmt, head in (("lammps", "ITEM: TIMESTEP"), ("xyz", f"{spheres}\n")):
            out = subprocess.run([p.store, "export", "--db", p.db, "--run", "e2e-0", "--sequence", "1",
                                  "--format", fmt], capture_output=True, text=True, check=True).stdout
            self.assertTrue(out.startswith(head), out[:80])


class Failures(PipelineTest):
    def make_items(self, count, run_id):
        # Deposits of 2000 spheres take the worker ~15 ms each, long enough to kill it mid-run.
        base = read_delimited(self.p.generate_sequential(os.path.join(self.p.dir, "seed.pb"), seed=3, n=2000,
                                                         side=6))
        path = os.path.join(self.p.dir, "items.pb")
        write_delimited(path, copies(base, count, run_id))
        return path

    def assert_complete(self, run_id, count):
        rows = self.p.query("SELECT c.sequence, COUNT(*) FROM configurations c JOIN configuration_results r "
                            "ON r.config_id = c.config_id WHERE c.run_id = ? GROUP BY c.sequence", (run_id,))
        self.assertEqual(sorted(rows), [(k, 1) for k in range(count)])
        self.assertEqual(self.p.query("SELECT COUNT(*), COUNT(DISTINCT run_id || '#' || sequence) "
                                      "FROM configurations"), [(count, count)])
        self.assertEqual(self.p.query("PRAGMA integrity_check"), [("ok",)])

    def test_analyzer_sigkill_mid_run(self):
        p, count = self.p, 120
        items = self.make_items(count, "killed-worker")
        # Small batches, so the doomed worker's first results are visible while it still has
        # most of the run queued.
        store = p.start_store("--exit-after-streams", "1", "--batch", "2")
        work = p.endpoint("work")
        feed = p.feed([items], work, "kill-analyzer")   # waits for a worker with every item ready
        doomed = p.start_worker("doomed", work)
        p.wait_for(lambda: p.query("SELECT COUNT(*) FROM configuration_results")[0][0] >= 1,
                   what="the doomed worker's first stored result")
        # Frozen first, so the items it has taken off the producer are in its queues when it dies.
        doomed.send_signal(signal.SIGSTOP)
        time.sleep(0.3)
        doomed.send_signal(signal.SIGKILL)
        doomed.wait()
        p.start_worker("survivor", work)
        self.assertEqual(p.wait(feed), 0, p.read_log("feed"))
        self.assertEqual(p.wait(store), 0)
        self.assert_complete("killed-worker", count)
        summary = p.read_log("feed").strip().splitlines()[-1]
        resent = int(re.search(r"(\d+) re-sent", summary).group(1))
        self.assertGreater(resent, 0, "the killed worker's queue was lost and re-sent: " + summary)
        self.assertIn("asking for", p.read_log("store"))

    def test_store_sigkill_and_restart(self):
        p, count = self.p, 120
        items = self.make_items(count, "killed-store")
        store = p.start_store()
        work = p.endpoint("work")
        p.start_worker("w1", work)
        p.start_worker("w2", work)
        feed = p.feed([items], work, "kill-store")
        p.wait_for(lambda: p.query("SELECT COUNT(*) FROM configuration_results")[0][0] >= 1,
                   what="the first stored result")
        store.send_signal(signal.SIGKILL)
        store.wait()
        before = p.query("SELECT COUNT(*) FROM configuration_results")[0][0]
        self.assertEqual(p.query("PRAGMA integrity_check"), [("ok",)])
        time.sleep(0.5)
        store = p.start_store("--exit-after-streams", "1", name="store-restarted")
        self.assertEqual(p.wait(feed), 0, p.read_log("feed") + p.read_log("store-restarted"))
        self.assertEqual(p.wait(store), 0)
        self.assertLess(before, count, "the kill landed mid-run")
        self.assert_complete("killed-store", count)
        self.assertEqual(p.query("SELECT COUNT(*) FROM analyses"), [(1,)])
        self.assertEqual(p.query("SELECT COUNT(*) FROM spheres")[0][0],
                         p.query("SELECT SUM(n_mobile + n_base) FROM configurations")[0][0])


class Replay(PipelineTest):
    def test_replay_twice(self):
        p = self.p
        items = os.path.join(p.dir, "items.pb")
        write_delimited(items, copies(read_delimited(p.generate_shaken(os.path.join(p.dir, "s.pb"), seed=5)),
                                      10, "replayed"))
        store = p.start_store()
        work, again = p.endpoint("work"), p.endpoint("replay")
        p.start_worker("w1", work, again)
        p.start_worker("w2", work, again)
        self.assertEqual(p.wait(p.feed([items], work, "original")), 0, p.read_log("feed"))
        snapshot = lambda a: p.query(f"SELECT config_id, {RESULT_COLUMNS} FROM configuration_results "
                                     "WHERE analysis_id = ? ORDER BY config_id", (a,))
        bridges = lambda a: p.query(f"SELECT config_id, {BRIDGE_COLUMNS} FROM bridges WHERE analysis_id = ? "
                                    "ORDER BY config_id, label", (a,))
        original, original_bridges = snapshot(1), bridges(1)
        self.assertEqual(len(original), 10)
        for k in (1, 2):
            proc = p.replay(again, "--run", "replayed", name=f"replay{k}")
            self.assertEqual(p.wait(proc), 0, p.read_log(f"replay{k}"))
            self.assertIn(f"analysis_id {k + 1}, complete", p.read_log(f"replay{k}"))
        self.assertEqual(p.query("SELECT analysis_id, kind FROM analyses ORDER BY analysis_id"),
                         [(1, "run"), (2, "replay"), (3, "replay")])
        self.assertEqual(snapshot(1), original, "old results untouched")
        self.assertEqual(bridges(1), original_bridges)
        for a in (2, 3):
            self.assertEqual(snapshot(a), original, f"analysis {a} has identical descriptors")
            self.assertEqual(bridges(a), original_bridges)
        self.assertEqual(p.query("SELECT COUNT(*) FROM configurations"), [(10,)], "raw bytes stored once")
        # A cycle range and a parameterised condition select subsets.
        proc = p.replay(again, "--run", "replayed", "--cycles", "2:4", name="replay-range")
        self.assertEqual(p.wait(proc), 0)
        self.assertEqual(p.query("SELECT COUNT(*) FROM configuration_results WHERE analysis_id = 4"), [(3,)])
        proc = p.replay(again, "--where", "analysis_id = :p1 AND sequence < :p2", "--param", "1",
                        "--param", "5", name="replay-where")
        self.assertEqual(p.wait(proc), 0, p.read_log("replay-where"))
        self.assertEqual(p.query("SELECT COUNT(*) FROM configuration_results WHERE analysis_id = 5"), [(5,)])
        # A condition that is not read-only SQL is refused before anything is sent.
        proc = p.replay(again, "--where", "1); DELETE FROM runs; --", name="replay-evil")
        self.assertNotEqual(p.wait(proc), 0)
        self.assertEqual(p.query("SELECT COUNT(*) FROM runs"), [(1,)])
        p.stop(store)


class Tracking(PipelineTest):
    """Bridges followed through time in the pipeline: `serve --track` tracks each analysis as it
    completes, two replays of the run give identical tables, tracking again writes nothing, and
    the spheres of an unchanging sequential deposit all survive."""

    def test_tracks_in_the_pipeline_replays_and_a_still_deposit(self):
        p = self.p
        shaken = p.generate_shaken(os.path.join(p.dir, "s.pb"), seed=7, cycles=6)  # every cycle sampled
        store = p.start_store("--track")
        work, again = p.endpoint("work"), p.endpoint("replay")
        p.start_worker("w1", work, again)
        self.assertEqual(p.wait(p.feed([shaken], work, "shaken")), 0, p.read_log("feed"))
        for k in (1, 2):
            proc = p.replay(again, "--run", read_delimited(shaken)[0].run_id, name=f"replay{k}")
            self.assertEqual(p.wait(proc), 0, p.read_log(f"replay{k}"))
        p.wait_for(lambda: p.query("SELECT COUNT(*) FROM trackings") == [(3,)], what="three trackings")

        def tables(analysis):
            key = "JOIN trackings k ON k.tracking_id = x.tracking_id JOIN configurations c ON c.config_id = x.config_id"
            events = p.query(f"SELECT c.sequence, x.kind, x.track_id, x.other_track_id, x.size_before, x.size_after, "
                             f"x.jaccard FROM bridge_events x {key} WHERE k.analysis_id = ? "
                             "ORDER BY c.sequence, x.track_id", (analysis,))
            frames = p.query(f"SELECT c.sequence, x.label, x.track_id FROM bridge_track_frames x {key} "
                             "WHERE k.analysis_id = ? ORDER BY c.sequence, x.label", (analysis,))
            tracks = p.query("SELECT t.track_id, born_by, ended_by, born_cycle, t.last_cycle, ended_cycle, t.frames, "
                             "first_size, last_size, max_size FROM bridge_tracks t JOIN trackings k "
                             "ON k.tracking_id = t.tracking_id WHERE k.analysis_id = ? ORDER BY t.track_id",
                             (analysis,))
            return events, frames, tracks

        original = tables(1)
        events, frames, tracks = original
        self.assertEqual(p.query("SELECT frames FROM trackings WHERE analysis_id = 1"), [(6,)])
        self.assertGreater(len(events), 0)
        self.assertGreater(len(tracks), 0)
        kinds = {row[1] for row in events}
        self.assertTrue(kinds <= {"birth", "death", "survive", "grow", "shrink", "exchange", "merge", "split"}, kinds)
        # Every tracked bridge row is a real bridge of at least two spheres, and every track's
        # frames add up.
        self.assertEqual(p.query("SELECT COUNT(*) FROM tracked_bridges WHERE analysis_id = 1"), [(len(frames),)])
        self.assertEqual(p.query("SELECT MIN(size) FROM tracked_bridges WHERE analysis_id = 1")[0][0] >= 2, True)
        self.assertEqual(sum(t[6] for t in tracks), len(frames))
        for a in (2, 3):
            self.assertEqual(tables(a), original, f"the replay's analysis {a} tracks identically")

        # The summary script reads these tables and draws its five figures.
        scripts = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts")
        figures = os.path.join(p.dir, "figures")
        summary = subprocess.run(["/usr/bin/python3", os.path.join(scripts, "tracking-summary.py"), "--db", p.db,
                                  "--out", figures, "--taus", "3"], capture_output=True, text=True, timeout=300)
        self.assertEqual(summary.returncode, 0, summary.stderr)
        self.assertIn("mean lifetime", summary.stdout)
        self.assertEqual(sorted(os.listdir(figures)),
                         ["lifetimes.png", "long-lived-bridge.png", "reorientation-vs-compaction.png",
                          "survival.png", "theta-vs-age.png"])

        # Asking again writes nothing.
        again_out = subprocess.run([p.store, "track", "--db", p.db, "--analysis", "1"], capture_output=True,
                                   text=True, timeout=120)
        self.assertEqual(again_out.returncode, 0, again_out.stderr)
        self.assertIn("tracked before", again_out.stdout)
        self.assertEqual(tables(1), original)
        # A tracking of fewer frames than the run now holds (made with --partial, or before an
        # extension) is redone whole, with the same result.
        import sqlite3
        con = sqlite3.connect(p.db)
        con.execute("UPDATE trackings SET frames = frames - 1 WHERE analysis_id = 1")
        con.commit()
        con.close()
        redo = subprocess.run([p.store, "track", "--db", p.db, "--analysis", "1"], capture_output=True,
                              text=True, timeout=120)
        self.assertEqual(redo.returncode, 0, redo.stderr)
        self.assertIn("replaces a tracking of fewer frames", redo.stdout)
        self.assertEqual(tables(1), original)
        self.assertEqual(p.query("SELECT COUNT(*), MAX(frames) FROM trackings WHERE analysis_id = 1"), [(1, 6)])
        bad = subprocess.run([p.store, "track", "--db", p.db, "--analysis", "1", "--threshold", "1.5"],
                             capture_output=True, text=True, timeout=120)
        self.assertEqual(bad.returncode, 2, bad.stderr)
        missing = subprocess.run([p.store, "track", "--db", p.db, "--analysis", "99"], capture_output=True,
                                 text=True, timeout=120)
        self.assertEqual(missing.returncode, 1)
        self.assertIn("no analysis 99", missing.stderr)

        # A sequential deposit repeated unchanged: no sphere rests on a sphere that rests on it,
        # so every bridge is one sphere and there is nothing of two or more to track; with
        # --min-size 1 every sphere is a track that survives every frame.
        still = os.path.join(p.dir, "still.pb")
        deposit = read_delimited(p.generate_sequential(os.path.join(p.dir, "q.pb"), seed=2, n=150))
        write_delimited(still, copies(deposit, 3, "still"))
        self.assertEqual(p.wait(p.feed([still], work, "still", name="feed-still")), 0, p.read_log("feed-still"))
        p.wait_for(lambda: p.query("SELECT COUNT(*) FROM trackings") == [(4,)], what="the still deposit tracked")
        self.assertEqual(p.query("SELECT MAX(size) FROM bridges WHERE analysis_id = 4"), [(1,)])
        self.assertEqual(p.query("SELECT tracks, events FROM trackings WHERE analysis_id = 4"), [(0, 0)])
        singles = subprocess.run([p.store, "track", "--db", p.db, "--analysis", "4", "--min-size", "1"],
                                 capture_output=True, text=True, timeout=120)
        self.assertEqual(singles.returncode, 0, singles.stderr)
        self.assertEqual(p.query("SELECT tracks, events FROM trackings WHERE analysis_id = 4 AND min_size = 1"),
                         [(150, 300)])
        self.assertEqual(p.query("SELECT kind, COUNT(*) FROM bridge_events e JOIN trackings k "
                                 "ON k.tracking_id = e.tracking_id WHERE k.analysis_id = 4 GROUP BY kind"),
                         [("survive", 300)])
        p.stop(store)


class Shutdown(PipelineTest):
    def test_sigterm_flushes_what_was_received(self):
        import zmq
        from arches.v1 import pipeline_pb2
        p = self.p
        # Batches that never fill nor age during the test: only the shutdown can write them.
        store = p.start_store("--batch", "1000", "--batch-ms", "600000")
        work = p.endpoint("work")
        worker = p.start_worker("w1", work)
        good = read_delimited(p.generate_shaken(os.path.join(p.dir, "s.pb"), seed=9, cycles=5))
        ctx = zmq.Context()
        control = ctx.socket(zmq.DEALER)  # the stream is started (the store refuses unstarted ones)
        control.connect(p.control)
        start = pipeline_pb2.Envelope(protocol_version=1)
        start.start.stream_id = "unended"
        control.send(start.SerializeToString())
        self.assertTrue(control.poll(10000), "the store answers the StreamStart")
        control.recv()
        push = ctx.socket(zmq.PUSH)
        push.bind(work)
        for k, c in enumerate(good):  # bare work items: no stream end, so no early flush
            e = pipeline_pb2.Envelope(protocol_version=1)
            e.work.stream_id = "unended"
            e.work.item = k
            e.work.configuration = c.SerializeToString()
            push.send(e.SerializeToString())
        time.sleep(2)  # the worker analyses them all and the store receives them
        self.assertEqual(p.query("SELECT COUNT(*) FROM configuration_results"), [(0,)], "nothing flushed yet")
        self.assertEqual(p.stop(worker), 0)
        self.assertEqual(p.stop(store), 0, p.read_log("store"))
        push.close(linger=0)
        control.close(linger=0)
        ctx.term()
        self.assertIn(f"flushing {len(good)} pending results", p.read_log("store"))
        self.assertEqual(p.query("SELECT COUNT(*) FROM configuration_results"), [(len(good),)])
        self.assertIn(f"{len(good)} analysed", p.read_log("w1"))


class Resume(PipelineTest):
    """A streamed generator run stopped (SIGINT) or killed (SIGKILL) and resumed with --resume,
    then extended with more cycles: every configuration of its file ends up stored exactly once,
    and its analysis is complete only when the run is."""

    def shake(self, name, cycles, *extra, checkpoint_every=2):
        p = self.p
        return p.spawn(name, [
            p.generator, "shake", "--n", "150", "--lx", "4", "--ly", "4", "--amplitude", "0.1", "--mc-sweeps", "20",
            "--drop-max-sweeps", "300", "--cycles", str(cycles), "--sample-every", "2", "--run-id", "resumed",
            "--checkpoint", "run.ckpt", "--checkpoint-every", str(checkpoint_every), "-o", "run.pb",
            "--stream", self.work, "--store-control", p.control, "--stream-timeout", "60", *extra])

    def logs(self, *names):
        return "".join(self.p.read_log(n) for n in names)

    def analysis(self):
        return self.p.query("SELECT expected_items, completed_at IS NOT NULL FROM analyses WHERE stream_id = 'resumed'")

    def stored(self):
        return self.p.query("SELECT COUNT(*) FROM configuration_results")[0][0]

    def assert_file_stored_once(self, count):
        configs = read_delimited(os.path.join(self.p.dir, "run.pb"))
        self.assertEqual([c.sequence for c in configs], list(range(count)))
        rows = self.p.query("SELECT c.sequence, COUNT(*), MIN(r.stream_item) FROM configurations c JOIN "
                            "configuration_results r ON r.config_id = c.config_id WHERE c.run_id = 'resumed' "
                            "GROUP BY c.sequence ORDER BY c.sequence")
        self.assertEqual(rows, [(k, 1, k) for k in range(count)], "each configuration once, as item == sequence")

    def test_stopped_killed_resumed_and_extended_run_loses_nothing(self):
        p = self.p
        self.work = p.endpoint("work")
        store = p.start_store("--allow-extension")
        worker = p.start_worker("w1", self.work)
        # Stopped by a signal: the end is not announced, so the analysis stays incomplete. The
        # worker is paused first, so the generator's pipe and queue fill: configurations written
        # to the file and checkpoint but never delivered, for the next session to recover.
        first = self.shake("gen1", 600)
        p.wait_for(lambda: self.stored() >= 10, what="first results stored")
        worker.send_signal(signal.SIGSTOP)
        time.sleep(1)
        self.assertEqual(p.stop(first, signal.SIGINT), 128 + signal.SIGINT, p.read_log("gen1"))
        worker.send_signal(signal.SIGCONT)
        self.assertIn("end not announced", p.read_log("gen1"))
        self.assertEqual(self.analysis(), [(None, 0)], "an interrupted run is not complete")
        # Killed outright, checkpointing only every 10 cycles: the next session regenerates
        # configurations the store already holds (they must arrive as the same bytes, not as a
        # conflict), and what was written but not delivered is read back from the run's file.
        second = self.shake("gen2", 600, "--resume", checkpoint_every=10)
        p.wait_for(lambda: self.stored() >= 60, what="the resumed session's results")
        second.kill()
        second.wait()
        self.assertEqual(self.analysis(), [(None, 0)])
        third = self.shake("gen3", 600, "--resume")
        self.assertEqual(p.wait(third), 0, p.read_log("gen3"))
        self.assertEqual(self.analysis(), [(300, 1)])
        self.assert_file_stored_once(300)
        # Extended: the stream grows and is complete again once the new items are in.
        fourth = self.shake("gen4", 640, "--resume")
        self.assertEqual(p.wait(fourth), 0, p.read_log("gen4"))
        self.assertEqual(self.analysis(), [(320, 1)])
        self.assert_file_stored_once(320)
        self.assertIn("extended from 300 to 320 items", p.read_log("store"))
        # The stopped session left configurations written but never delivered (its queue, and the
        # items in flight when it exited); a resumed session sent them from the file.
        self.assertRegex(p.read_log("gen1"), r"\(some not confirmed stored; [1-9]\d* more written but not sent\)")
        self.assertIn("of an earlier session recovered for the store", self.logs("gen2", "gen3"))
        store_log = p.read_log("store")
        self.assertNotIn("different contents", store_log)
        self.assertNotIn("rejected", store_log.replace("rejected: none", ""))
        for name in ("gen1", "gen2", "gen3", "gen4"):
            self.assertNotIn("inconsistent", p.read_log(name), name)
        self.assertEqual(p.query("PRAGMA integrity_check"), [("ok",)])
        p.stop(store)


class BadInput(PipelineTest):
    def test_bad_input_on_every_socket(self):
        import zmq
        from arches.v1 import pipeline_pb2
        p = self.p
        limit = 1 << 20
        store = p.start_store("--max-message-bytes", str(limit))
        work, attack = p.endpoint("work"), p.endpoint("attack")
        worker = p.start_worker("w1", work, attack, extra=("--max-message-bytes", str(limit)))
        items = os.path.join(p.dir, "items.pb")
        good = read_delimited(p.generate_shaken(os.path.join(p.dir, "s.pb"), seed=7, cycles=3))
        write_delimited(items, copies(good, 3, "good"))
        self.assertEqual(p.wait(p.feed([items], work, "before")), 0, p.read_log("feed"))
        before = p.query(f"SELECT {RESULT_COLUMNS} FROM configuration_results ORDER BY config_id")

        rng = random.Random(1)
        ctx = zmq.Context()
        valid_result = pipeline_pb2.Envelope(protocol_version=1)
        valid_result.result.stream_id = "attack"
        valid_result.result.item = 0
        valid_result.result.configuration = good[0].SerializeToString()
        valid_result.result.analysis.run_id = good[0].run_id
        valid_result.result.analysis.n_mobile = len(good[0].positions) // 3
        valid_result.result.analysis.sphere_alpha.extend([0, 1])  # wrong length: inconsistent
        bad_config = type(good[0])()
        bad_config.CopyFrom(good[0])
        del bad_config.supports[-1]                                 # supports not 3 per sphere
        valid_work = pipeline_pb2.Envelope(protocol_version=1)
        valid_work.work.stream_id = "attack"
        valid_work.work.configuration = bad_config.SerializeToString()
        garbage = [bytes(rng.getrandbits(8) for _ in range(200)),
                   valid_result.SerializeToString()[:37],
                   b"\xff" * (limit + limit // 2)]

        results = ctx.socket(zmq.PUSH)
        results.connect(p.results)
        for frame in garbage + [valid_result.SerializeToString(), valid_work.SerializeToString()]:
            results.send(frame)
        control = ctx.socket(zmq.DEALER)
        control.connect(p.control)
        end = pipeline_pb2.Envelope(protocol_version=1)
        end.end.stream_id = "before"
        end.end.expected_items = 1  # contradicts the 3 items already stored
        for frame in garbage + [end.SerializeToString(), valid_work.SerializeToString()]:
            control.send(frame)
        control.send_multipart([b"two", b"frames"])
        to_worker = ctx.socket(zmq.PUSH)
        to_worker.bind(attack)
        for frame in garbage + [valid_work.SerializeToString(), valid_result.SerializeToString()]:
            to_worker.send(frame)
        time.sleep(1.5)
        for s in (results, control, to_worker):
            s.close(linger=1000)
        ctx.term()

        self.assertIsNone(store.poll(), "store still running")
        self.assertIsNone(worker.poll(), "worker still running")
        # The pipeline still works and nothing stored was damaged.
        write_delimited(items, copies(good, 3, "after"))
        self.assertEqual(p.wait(p.feed([items], work, "after", name="feed-after")), 0, p.read_log("feed-after"))
        self.assertEqual(p.query(f"SELECT {RESULT_COLUMNS} FROM configuration_results WHERE analysis_id = 1 "
                                 "ORDER BY config_id"), before)
        self.assertEqual(p.query("SELECT COUNT(*) FROM configuration_results"), [(6,)])
        self.assertEqual(p.query("PRAGMA integrity_check"), [("ok",)])
        self.assertEqual(p.stop(store), 0)
        self.assertEqual(p.stop(worker), 0)
        store_log, worker_log = p.read_log("store"), p.read_log("w1")
        for category in ("undecodable", "oversized", "inconsistent", "unexpected", "malformed"):
            self.assertIn(f"rejected {category}", store_log, category)
        for category in ("undecodable", "oversized", "invalid-configuration", "unexpected"):
            self.assertIn(f"rejected {category}", worker_log, category)
        summary = [l for l in store_log.splitlines() if "[store] stopped" in l][-1]
        self.assertRegex(summary, r"oversized=2 ")  # one on each of the store's sockets


class ProtocolAbuse(PipelineTest):
    """The store's protocol state machine against a peer that speaks the protocol but lies: a
    forged StreamEnd, a 2^63 count, 30 MiB descriptions, results for a stream that never started
    and an item 2^64 - 1 are refused and counted, and nothing stored changes."""

    def test_forged_control_and_results_are_refused(self):
        import zmq
        from arches.v1 import pipeline_pb2
        p = self.p
        store = p.start_store("--quarantine-ms", "1500")
        work, attack = p.endpoint("work"), p.endpoint("attack")
        worker = p.start_worker("w1", work, attack)
        items = os.path.join(p.dir, "items.pb")
        good = read_delimited(p.generate_shaken(os.path.join(p.dir, "s.pb"), seed=3, cycles=2))
        write_delimited(items, copies(good, 2, "good"))
        self.assertEqual(p.wait(p.feed([items], work, "good")), 0, p.read_log("feed"))
        state = "SELECT analysis_id, expected_items, completed_at IS NOT NULL FROM analyses ORDER BY analysis_id"
        before, db_bytes = p.query(state), os.path.getsize(p.db)
        self.assertEqual(before, [(1, 2, 1)])

        ctx = zmq.Context()
        forger = ctx.socket(zmq.DEALER)
        forger.connect(p.control)

        def envelope(**body):
            e = pipeline_pb2.Envelope(protocol_version=1)
            for name, fields in body.items():
                getattr(e, name).CopyFrom(fields)
            return e.SerializeToString()

        # A lone StreamEnd from a stranger, then a session of its own: the complete analysis stays.
        forger.send(envelope(end=pipeline_pb2.StreamEnd(stream_id="good", expected_items=3)))
        forger.send(envelope(start=pipeline_pb2.StreamStart(stream_id="good", kind=pipeline_pb2.STREAM_KIND_REPLAY)))
        time.sleep(0.3)
        forger.send(envelope(end=pipeline_pb2.StreamEnd(stream_id="good", expected_items=3)))
        # A count of 2^63, and three 30 MiB descriptions.
        forger.send(envelope(start=pipeline_pb2.StreamStart(stream_id="huge", kind=pipeline_pb2.STREAM_KIND_REPLAY)))
        time.sleep(0.3)
        forger.send(envelope(end=pipeline_pb2.StreamEnd(stream_id="huge", expected_items=1 << 63)))
        for k in range(3):
            forger.send(envelope(start=pipeline_pb2.StreamStart(stream_id=f"wordy{k}", description="x" * (30 << 20))))
        # Work for a stream that never starts, and item 2^64 - 1 of the complete one: the worker
        # analyses both; the store must refuse the results.
        to_worker = ctx.socket(zmq.PUSH)
        to_worker.bind(attack)
        for stream_id, item in (("ghost", 0), ("good", (1 << 64) - 1)):
            w = pipeline_pb2.WorkItem(stream_id=stream_id, item=item, configuration=good[0].SerializeToString(),
                                      kind=pipeline_pb2.STREAM_KIND_REPLAY)
            w.request.sphere_states = w.request.bridges = True
            to_worker.send(envelope(work=w))
        # Progress, not time: both results reached the store and were refused (the ghost's once
        # its 1.5 s quarantine ran out), whatever the machine's speed.
        p.wait_for(lambda: "rejected unknown-stream" in p.read_log("store")
                   and "item 18446744073709551615 beyond" in p.read_log("store"), what="both forged results refused")
        for sock in (forger, to_worker):
            sock.close(linger=1000)
        ctx.term()

        self.assertIsNone(store.poll(), "store still running")
        after = p.query(state)
        self.assertEqual([row for row in after if row[0] == 1], before, "the complete analysis is untouched")
        self.assertEqual(p.query("SELECT COUNT(*) FROM configuration_results"), [(2,)])
        self.assertEqual(p.query("SELECT COUNT(*) FROM analyses WHERE stream_id IN ('ghost', 'huge')"), [(1,)])
        self.assertEqual(p.query("SELECT expected_items FROM analyses WHERE stream_id = 'huge'"), [(None,)])
        self.assertEqual(p.query("SELECT COUNT(*) FROM analyses WHERE stream_id LIKE 'wordy%'"), [(0,)])
        self.assertLess(os.path.getsize(p.db) - db_bytes, 1 << 20, "descriptions were not stored")
        self.assertEqual(p.stop(store), 0)
        self.assertEqual(p.stop(worker), 0)
        log = p.read_log("store")
        summary = [line for line in log.splitlines() if "[store] stopped" in line][-1]
        self.assertRegex(summary, r"out-of-bounds=5\b")    # 2^63, three descriptions, item 2^64 - 1
        self.assertRegex(summary, r"unknown-stream=1\b")   # the ghost's result, after its quarantine
        self.assertRegex(summary, r"unexpected=1\b")       # the stranger's StreamEnd
        self.assertRegex(summary, r"inconsistent=1\b")     # reopening the complete analysis


def non_loopback_ipv4():
    """An IPv4 address of this host that other hosts could reach (None if it has none)."""
    import socket
    try:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.connect(("10.255.255.255", 9))  # chooses a route; sends nothing
            address = s.getsockname()[0]
    except OSError:
        address = socket.gethostbyname(socket.gethostname())
    return None if address.startswith("127.") else address


def free_tcp_port(address):
    import socket
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind((address, 0))
        return s.getsockname()[1]


# Three peers that must be refused: a plain-text PUSH, a CURVE client with the store's key but an
# unlisted client key, and a CURVE client holding a wrong server key; each pushes a forged result.
STRANGERS = """
import sys, time, zmq
results, control, forged, store_key, intruder_public, intruder_secret = sys.argv[1:7]
frame = open(forged, "rb").read()
ctx = zmq.Context()
sockets = []
for endpoint, server_key in ((results, None), (results, store_key), (control, intruder_public)):
    s = ctx.socket(zmq.PUSH)
    s.linger = 0
    if server_key:
        s.curve_publickey, s.curve_secretkey = intruder_public.encode(), intruder_secret.encode()
        s.curve_serverkey = server_key.encode()
    s.connect(endpoint)
    try:
        s.send(frame, zmq.NOBLOCK)
    except zmq.Again:
        pass  # no handshake completed: the frame never leaves, which is the point
    sockets.append(s)
time.sleep(600)
"""


class Curve(PipelineTest):
    """CURVE on a non-loopback address, as across hosts: the pipeline runs authenticated, and a
    plain-text peer, a peer with an unlisted key and a peer holding the wrong server key are
    refused, counted and logged, and nothing they send is stored."""

    def test_authenticated_pipeline_refuses_strangers(self):
        from arches.v1 import pipeline_pb2
        p = self.p
        address = non_loopback_ipv4()
        if address is None:
            self.skipTest("this host has no non-loopback IPv4 address")
        results, control, work = (f"tcp://{address}:{free_tcp_port(address)}" for _ in range(3))
        keys, strangers = os.path.join(p.dir, "keys"), os.path.join(p.dir, "strangers")
        for directory, names in ((keys, ["store", "generator", "analyzer"]), (strangers, ["intruder"])):
            subprocess.run([p.store, "keygen", "--dir", directory, *names], check=True, stdout=subprocess.DEVNULL)
        key = lambda name: os.path.join(keys, name)  # noqa: E731

        # Beyond loopback, no keys means no service unless --plaintext says so.
        refused = subprocess.run([p.store, "serve", "--db", p.db, "--results", results, "--control", control],
                                 capture_output=True, text=True, timeout=60)
        self.assertEqual(refused.returncode, 2, refused.stderr)
        self.assertIn("--curve-key", refused.stderr)
        self.assertEqual(len(refused.stderr.strip().splitlines()), 1, refused.stderr)

        store = p.spawn("store", [p.store, "serve", "--db", p.db, "--results", results, "--control", control,
                                  "--batch-ms", "50", "--curve-key", key("store.key"), "--curve-allow", keys])
        worker = p.spawn("w1", [p.analyzer, "worker", "--name", "w1", "--input", work, "--results", results,
                                "--curve-key", key("analyzer.key"), "--store-key", key("store.pub"),
                                "--producer-key", key("generator.pub")])
        generator = p.spawn("generator", [p.generator, "sequential", "--n", "100", "--lx", "4", "--ly", "4",
                                          "--seed", "5", "-o", os.path.join(p.dir, "g.pb"), "--stream", work,
                                          "--store-control", control, "--curve-key", key("generator.key"),
                                          "--curve-allow", key("analyzer.pub"), "--store-key", key("store.pub")])
        self.assertEqual(p.wait(generator, timeout=120), 0, p.read_log("generator"))
        self.assertEqual(p.query("SELECT COUNT(*) FROM analyses WHERE completed_at IS NOT NULL"), [(1,)])

        def forged_result():
            r = pipeline_pb2.AnalysedResult(stream_id="forged", item=0, worker="forger")
            r.configuration = p.query("SELECT raw FROM configurations LIMIT 1")[0][0]
            return pipeline_pb2.Envelope(protocol_version=1, result=r).SerializeToString()

        def public_key(path):
            with open(path) as f:
                return next(line.split("=", 1)[1].strip() for line in f if line.startswith("public"))

        with open(os.path.join(strangers, "intruder.key")) as f:
            secret = next(line.split("=", 1)[1].strip() for line in f if line.startswith("secret"))
        forged = os.path.join(p.dir, "forged.bin")
        with open(forged, "wb") as f:
            f.write(forged_result())
        # The strangers run in a process of their own, killed at the end: libzmq can block a
        # context's termination while a refused CURVE handshake is being retried.
        p.spawn("strangers", ["/usr/bin/python3", "-c", STRANGERS, results, control, forged,
                              public_key(key("store.pub")), public_key(os.path.join(strangers, "intruder.pub")),
                              secret])
        # The plain-text peer is the only handshake failure on results, the misled one the only
        # one on control (libzmq reports the first as a mechanism mismatch or without detail).
        p.wait_for(lambda: "rejected unauthenticated on results" in p.read_log("store")
                   and "rejected handshake on results" in p.read_log("store")
                   and "rejected handshake on control" in p.read_log("store"), what="three strangers refused")
        self.assertIn("does not decrypt", p.read_log("store"))

        self.assertIsNone(store.poll(), "store still running")
        self.assertEqual(p.query("SELECT COUNT(*) FROM configuration_results"), [(1,)])
        self.assertEqual(p.query("SELECT COUNT(*) FROM configuration_results WHERE worker = 'forger'"), [(0,)])
        self.assertEqual(p.query("SELECT COUNT(*) FROM analyses WHERE stream_id = 'forged'"), [(0,)])
        self.assertEqual(p.stop(store), 0)
        self.assertEqual(p.stop(worker), 0)
        log = p.read_log("store")
        self.assertIn("CURVE (3 client keys)", log)
        summary = [line for line in log.splitlines() if "[store] stopped" in line][-1]
        self.assertRegex(summary, r"unauthenticated=[1-9]")
        self.assertRegex(summary, r"handshake=[2-9]|handshake=\d\d")
        self.assertIn("admitted client", p.read_log("generator"))


class Errors(PipelineTest):
    """Errors are one line on stderr with a documented exit code; replay honours --timeout."""

    def run_tool(self, argv, timeout=120):
        # The timeout is a hang guard; nothing here depends on how fast the machine is.
        return subprocess.run(argv, capture_output=True, text=True, timeout=timeout, cwd=self.p.dir)

    def test_one_line_errors_exit_codes_and_replay_timeout(self):
        p = self.p
        missing = self.run_tool([p.store, "summary", "--db", os.path.join(p.dir, "absent.db")])
        self.assertEqual(missing.returncode, 1)
        self.assertEqual(missing.stdout, "")
        self.assertEqual(len(missing.stderr.strip().splitlines()), 1, missing.stderr)
        self.assertIn("cannot open database", missing.stderr)
        self.assertEqual(self.run_tool([p.store, "serve", "--no-such-flag"]).returncode, 2)
        self.assertIn("Exit codes:", self.run_tool([p.store, "--help"]).stdout)

        # Bad JSON (a bare NaN) and invalid UTF-8 in a run id: one line each, naming the problem.
        seq = read_delimited(p.generate_sequential(os.path.join(p.dir, "d.pb"), seed=2, n=60, side=3))[0]
        from google.protobuf import json_format
        text = json_format.MessageToJson(seq)
        bad_json = os.path.join(p.dir, "nan.json")
        with open(bad_json, "w") as f:
            f.write(re.sub(r'"diameter": [0-9.]+', '"diameter": NaN', text, count=1))
        raw = bytearray(open(os.path.join(p.dir, "d.pb"), "rb").read())
        at = raw.find(seq.run_id.encode())
        raw[at] = 0xFF
        bad_utf8 = os.path.join(p.dir, "utf8.pb")
        open(bad_utf8, "wb").write(bytes(raw))
        for path, says in ((bad_json, "not a valid arches.v1.Configuration"), (bad_utf8, "invalid UTF-8")):
            r = self.run_tool([p.analyzer, "analyze", "--input", path, "--output", os.path.join(p.dir, "out.json")])
            self.assertEqual(r.returncode, 3, r.stderr)
            self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
            self.assertIn(says, r.stderr)

        # A replay with no worker gives up after --timeout and says why (exit 3).
        items = os.path.join(p.dir, "items.pb")
        write_delimited(items, copies([seq], 2, "stored"))
        store = p.start_store()
        work = p.endpoint("work")
        worker = p.start_worker("w1", work)
        self.assertEqual(p.wait(p.feed([items], work, "stored")), 0, p.read_log("feed"))
        self.assertEqual(p.stop(worker), 0)
        started = time.monotonic()
        r = self.run_tool([p.store, "replay", "--db", p.db, "--bind", p.endpoint("nobody"), "--control", p.control,
                           "--timeout", "1"])
        self.assertEqual(r.returncode, 3, r.stdout + r.stderr)
        self.assertIn("no analyzer worker took item 0", r.stderr)
        self.assertIn("INTERRUPTED: no analyzer worker", r.stdout)
        self.assertNotIn("matched no configuration", r.stderr)
        self.assertLess(time.monotonic() - started, 100, "the replay waited for its --timeout, not forever")
        self.assertEqual(p.stop(store), 0)


if __name__ == "__main__":
    unittest.main()
