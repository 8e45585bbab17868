"""driver_core: what scripts/adapt and scripts/hyperthermia share (one place for each idea).

- find_tool: the one lookup order of the stage executables (TOOL_ORDER below).
- StageRunner: runs a stage in its own process group, decodes its output whatever its bytes, shows
  and collects its warnings, and stops it (the whole group) on SIGINT/SIGTERM.
- Stamps / run_recorded: resume by content (make semantics): a stage whose tool, options and input
  contents are unchanged and whose outputs are as it wrote them is skipped. Paths inside OUTDIR are
  recorded relative to it, so a moved or copied OUTDIR resumes.
- OutputFolder: the driver owns only what it writes: a lock against a second concurrent run, a
  manifest of the files and folders it wrote, refusal of an OUTDIR holding the input or files of
  the names it writes that it did not write.
- solver_command, check_solution: any solver by command (docs/solver-stage.md), and a solution
  that is for another grid or holds non-finite or absurd values is an error, never a result.
- publish_file: a final result linked into OUTDIR (a hard link: the same bytes, no copy), and a
  stage's outputs detached from OUTDIR before it runs (a stage writing in place must not change
  the published results).
- load_json, load_stage_file, write_atomic, copy_atomic, finite_float, mesh_regions.
"""

import argparse
import errno
import fcntl
import hashlib
import json
import math
import os
import shlex
import shutil
import signal
import subprocess
import sys
import threading
import time

SCRIPT_DIR = os.path.dirname(os.path.realpath(__file__))
REPO_ROOT = os.path.dirname(SCRIPT_DIR)

# The stage executables are looked up in this order, the first executable file wins:
#   1. $OFFSETMESH_BIN/NAME (when the variable is set)
#   2. REPO/build/bin/NAME, beside the scripts of a source tree (scripts/../build/bin)
#   3. NAME beside this module (an installed tree: PREFIX/bin holds adapt and the tools)
#   4. NAME on PATH
TOOL_ORDER = "$OFFSETMESH_BIN, then build/bin beside the scripts (scripts/../build/bin), then the scripts' own folder, then PATH"

MANIFEST_NAME = ".offsetmesh-manifest.json"
LOCK_NAME = ".offsetmesh-lock"
MANIFEST_FORMAT = "offsetmesh-driver-manifest"
MANIFEST_VERSION = 1
STAMP_DIR = ".stamps"
STAMP_FORMAT = "offsetmesh-stage-stamp"
STAMP_VERSION = 3  # 3: file contents hashed with BLAKE2b (2: SHA-256)
HASH_CHUNK = 1 << 20
# A solution value beyond this magnitude is taken for a blow-up (an unstable time step, a singular
# system), never for a temperature: no problem of the project's units comes near it.
ABSURD_VALUE = 1e30


class DriverError(Exception):
    """A stage failed or an input is unusable: the message is for the user; exit status 1."""


class Interrupted(Exception):
    """SIGINT or SIGTERM reached the driver; the running stages have been stopped."""

    def __init__(self, signum):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


def text_of(data):
    """Bytes from a tool or a file as text, whatever their encoding (undecodable bytes replaced)."""
    if data is None:
        return ""
    if isinstance(data, str):
        return data
    return data.decode("utf-8", errors="replace")


def display_path(path):
    """A path as text for a message, even when its bytes are not UTF-8."""
    return os.fsencode(path).decode("utf-8", errors="replace")


# ---------------------------------------------------------------------------------------------
# Messages

class Log:
    def __init__(self, prog, verbose, quiet):
        self.prog, self.verbose, self.quiet = prog, verbose, quiet
        self.warnings = []  # [{"stage", "iteration", "message"}], for report.json
        self.lock = threading.Lock()

    def info(self, msg):
        if not self.quiet:
            print(f"[{self.prog}] {msg}", file=sys.stderr, flush=True)

    def detail(self, msg):
        if self.verbose and not self.quiet:
            print(f"[{self.prog}] {msg}", file=sys.stderr, flush=True)

    def warning(self, stage, iteration, message):
        """Shown even with -q: a warning is never dropped."""
        with self.lock:
            self.warnings.append({"stage": stage, "iteration": iteration, "message": message})
            where = stage if iteration is None else f"{stage}, iteration {iteration}"
            print(f"[{self.prog}] warning ({where}): {message}", file=sys.stderr, flush=True)


def warning_lines(stderr):
    """The lines of a stage's stderr that are warnings (libcommon's log_warning writes
    "[tool] warning: ..."; any line with the word counts)."""
    return [line.strip() for line in stderr.splitlines() if "warning" in line.lower()]


# ---------------------------------------------------------------------------------------------
# Tools

def tool_candidates(name):
    candidates = []
    if os.environ.get("OFFSETMESH_BIN"):
        candidates.append(os.path.join(os.environ["OFFSETMESH_BIN"], name))
    candidates.append(os.path.join(REPO_ROOT, "build", "bin", name))
    candidates.append(os.path.join(SCRIPT_DIR, name))
    return candidates


def find_tool(name):
    """The stage executable NAME in TOOL_ORDER; None when missing."""
    for c in tool_candidates(name):
        if os.path.isfile(c) and os.access(c, os.X_OK):
            return c
    return shutil.which(name)


def require_tool(name):
    path = find_tool(name)
    if path is None:
        raise DriverError(f"{name} not found (looked in {TOOL_ORDER}); build it first (scripts/build)")
    return path


def solver_command(spec):
    """--solver SPEC as an argument vector: fem2d (the stage executable), freefem
    (scripts/solvers/freefem.sh) or any command line (shlex-split; its program an executable path
    or a name on PATH), called as CMD GRID SYSTEM -o SOLUTION --vtu VTU (docs/solver-stage.md)."""
    if spec == "fem2d":
        return [require_tool("fem2d")]
    if spec == "freefem":
        path = os.path.join(SCRIPT_DIR, "solvers", "freefem.sh")
        if not (os.path.isfile(path) and os.access(path, os.X_OK)):
            raise DriverError(f"{path}: the FreeFem++ solver script is missing or not executable")
        return [path]
    try:
        argv = shlex.split(spec)
    except ValueError as e:
        raise DriverError(f"--solver {spec!r}: cannot split the command line: {e}")
    if not argv:
        raise DriverError("--solver: empty command")
    program = argv[0]
    if os.sep in program:
        path = os.path.abspath(program)
        if not os.path.isfile(path):
            raise DriverError(f"--solver {spec!r}: {program}: no such file")
        if not os.access(path, os.X_OK):
            raise DriverError(f"--solver {spec!r}: {program}: not executable (chmod +x, or name its interpreter: "
                              f"--solver 'python3 {program}')")
    else:
        path = shutil.which(program)
        if path is None:
            raise DriverError(f"--solver {spec!r}: {program}: command not found on PATH")
    return [path] + argv[1:]


def mpi_launcher(ranks):
    """--solver-ranks N: the launcher words that start the solver on N MPI ranks ([] for one rank).
    The launcher is $MPIEXEC, else mpiexec on PATH (the MPI standard's name; CMake's FindMPI finds
    the same). With Open MPI: --oversubscribe (more ranks than free cores is allowed) and, run as
    root, --allow-run-as-root."""
    if ranks <= 1:
        return []
    program = os.environ.get("MPIEXEC") or "mpiexec"
    path = shutil.which(program)
    if path is None:
        raise DriverError(f"--solver-ranks {ranks}: {program}: no MPI launcher on PATH (install openmpi-bin, or "
                          f"set MPIEXEC)")
    argv = [path, "-n", str(ranks)]
    try:
        version = subprocess.run([path, "--version"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                 timeout=30).stdout
    except (OSError, subprocess.TimeoutExpired) as e:
        raise DriverError(f"--solver-ranks {ranks}: {path} --version: {e}")
    if "Open MPI" in version or "OpenRTE" in version:
        argv.append("--oversubscribe")
        if os.geteuid() == 0:
            argv.append("--allow-run-as-root")
    return argv


def finite_float(text):
    """argparse type: a finite number (nan and inf are refused as usage errors)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid number: {text!r}")
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r}: must be a finite number")
    return value


# ---------------------------------------------------------------------------------------------
# Running a stage

class StageRunner:
    """Runs the stages. Each stage is its own process group; SIGINT/SIGTERM to the driver stop every
    running group and raise Interrupted. The lock file's descriptor is inherited by the stages, so
    an OUTDIR stays locked while a stage orphaned by a SIGKILL of the driver still runs."""

    def __init__(self, log, keep_fds=()):
        self.log = log
        self.keep_fds = tuple(keep_fds)
        self.running = set()
        self.guard = threading.RLock()
        self.stopped = None  # the signal that stopped the run
        self.spawning = False  # the main thread is between starting a stage and registering it

    def install_signal_handlers(self):
        for s in (signal.SIGINT, signal.SIGTERM):
            signal.signal(s, self._on_signal)

    def _on_signal(self, signum, frame):
        first = self.stopped is None
        self.stopped = signum
        self.stop_all()
        # While the main thread starts a stage the exception waits: the stage, once registered,
        # is stopped and Interrupted raised there (never an unregistered orphan).
        if first and not self.spawning:
            raise Interrupted(signum)

    def stop_all(self):
        with self.guard:
            for proc in list(self.running):
                try:
                    os.killpg(proc.pid, signal.SIGTERM)
                except (ProcessLookupError, PermissionError):
                    pass

    def run(self, stage, argv, iteration=None, ok_codes=(0,)):
        """Runs one stage; returns (exit status, stdout text, warning lines, seconds). DriverError
        with the stage's own message (its stderr) on failure."""
        self.log.detail("$ " + " ".join(shlex.quote(display_path(a)) for a in argv))
        start = time.monotonic()
        main = threading.current_thread() is threading.main_thread()
        with self.guard:
            if main:
                self.spawning = True
            try:
                if self.stopped is not None:
                    raise Interrupted(self.stopped)
                try:
                    proc = subprocess.Popen(argv, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                            stderr=subprocess.PIPE, start_new_session=True, pass_fds=self.keep_fds)
                except OSError as e:
                    raise DriverError(f"{stage}: cannot run {display_path(argv[0])}: {e.strerror or e}")
                self.running.add(proc)
            finally:
                if main:
                    self.spawning = False
        try:
            if self.stopped is not None:  # a signal came while the stage was being started
                raise Interrupted(self.stopped)
            out, err = proc.communicate()
        except BaseException:
            try:
                os.killpg(proc.pid, signal.SIGTERM)
            except (ProcessLookupError, PermissionError):
                pass
            proc.wait()
            raise
        finally:
            with self.guard:
                self.running.discard(proc)
        seconds = time.monotonic() - start
        out, err = text_of(out), text_of(err)
        if self.stopped is not None:
            raise Interrupted(self.stopped)
        if err and self.log.verbose and not self.log.quiet:
            sys.stderr.write(err)
        warnings = warning_lines(err)
        if proc.returncode not in ok_codes:
            message = err.strip() or f"(no message; exit status {proc.returncode})"
            if proc.returncode < 0:
                message += f" (killed by signal {signal.Signals(-proc.returncode).name})"
            raise DriverError(f"{stage} failed (exit status {proc.returncode}):\n{message}")
        for w in warnings:
            self.log.warning(stage, iteration, w)
        return proc.returncode, out, warnings, seconds


# ---------------------------------------------------------------------------------------------
# Resume by content

def file_digest(path):
    """The file's contents hashed (BLAKE2b, 256 bits: about twice SHA-256's speed here, and the
    driver hashes every stage's inputs and outputs)."""
    h = hashlib.blake2b(digest_size=32)
    # Into one reused buffer, unbuffered: a new bytes object per chunk cost as much again as the
    # hashing (see docs/decisions.md#driver-hash-buffer).
    buf = memoryview(bytearray(HASH_CHUNK))
    with open(path, "rb", buffering=0) as f:
        while True:
            n = f.readinto(buf)
            if not n:
                break
            h.update(buf[:n])
    return h.hexdigest()


class DigestCache:
    """file_digest once per file version within a run: a stage's output is hashed when its stamp
    is written and found again, unchanged, as the next stage's input (the key: device, inode, size,
    modification time in ns; any change to the file hashes it again)."""

    def __init__(self):
        self.known = {}
        self.lock = threading.Lock()

    def __call__(self, path):
        st = os.stat(path)
        version = (st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns)
        with self.lock:
            digest = self.known.get(version)
        if digest is None:
            digest = file_digest(path)
            with self.lock:
                self.known[version] = digest
        return digest


def inside(path, folder):
    """PATH is FOLDER or lies under it (symbolic links resolved)."""
    p, f = os.path.realpath(path), os.path.realpath(folder)
    return p == f or p.startswith(f.rstrip(os.sep) + os.sep)


class Stamps:
    """One stamp file per stage run, FOLDER/.stamps/NAME.json: the key (hash of the tool binary, the
    options, the contents of every input), the outputs' hashes, the stage's exit status, stdout and
    warnings (replayed when it is skipped). Paths under OUTDIR enter the key relative to OUTDIR and
    input files by content only, so neither a moved OUTDIR nor another spelling of a path redoes a
    stage. The stamp is written after the outputs: a run killed mid-stage redoes that stage."""

    VERBOSITY_FLAGS = ("-v", "-q")  # change the stages' chatter only, never their outputs

    def __init__(self, outdir, force):
        self.outdir = outdir
        self.force = force
        self.tool_hashes = {}
        self.lock = threading.Lock()
        self.digest = DigestCache()

    def tool_hash(self, path):
        with self.lock:
            if path not in self.tool_hashes:
                self.tool_hashes[path] = self.digest(path) if os.path.isfile(path) else path
            return self.tool_hashes[path]

    def canonical(self, arg, inputs):
        if arg in inputs:
            return f"<input {inputs.index(arg)}>"
        if os.sep in arg and inside(arg, self.outdir):
            return "<outdir>/" + os.path.relpath(os.path.realpath(arg), os.path.realpath(self.outdir))
        return arg

    def key(self, argv, inputs, program_args=1):
        """PROGRAM_ARGS: how many leading words of ARGV are the program (hashed by content)."""
        record = {
            "tool": [self.tool_hash(a) if os.path.isfile(a) else a for a in argv[:program_args]],
            "argv": [self.canonical(a, inputs) for a in argv[program_args:] if a not in self.VERBOSITY_FLAGS],
            "inputs": [self.digest(p) if os.path.isfile(p) else None for p in inputs],
            # The stage files' encoding changes the outputs' bytes (formats/README.md).
            "encoding": os.environ.get("OFFSETMESH_ENCODING", ""),
        }
        return hashlib.sha256(json.dumps(record, sort_keys=True).encode()).hexdigest()

    @staticmethod
    def path(folder, name):
        return os.path.join(folder, STAMP_DIR, name + ".json")

    def lookup(self, folder, name, key):
        """The stamp when the stage is up to date: same key, every recorded output unchanged."""
        if self.force:
            return None
        try:
            with open(self.path(folder, name), encoding="utf-8", errors="replace") as f:
                stamp = json.load(f)
        except (OSError, ValueError):
            return None
        if stamp.get("format") != STAMP_FORMAT or stamp.get("version") != STAMP_VERSION or stamp.get("key") != key:
            return None
        for rel, digest in stamp.get("outputs", {}).items():
            p = os.path.join(folder, rel)
            if not os.path.isfile(p) or self.digest(p) != digest:
                return None
        return stamp

    def forget(self, folder, name):
        try:
            os.remove(self.path(folder, name))
        except FileNotFoundError:
            pass

    def record(self, folder, name, key, outputs, status, stdout, warnings):
        stamp = {"format": STAMP_FORMAT, "version": STAMP_VERSION, "stage": name, "key": key,
                 "outputs": {os.path.relpath(p, folder): self.digest(p) for p in outputs if os.path.isfile(p)},
                 "status": status, "stdout": stdout, "warnings": warnings}
        os.makedirs(os.path.join(folder, STAMP_DIR), exist_ok=True)
        write_atomic(self.path(folder, name), json.dumps(stamp, indent=1) + "\n")


def remove_files(paths):
    for p in paths:
        try:
            os.remove(p)
        except FileNotFoundError:
            pass


def run_recorded(runner, stamps, folder, name, stage, argv, inputs, outputs, iteration=None, ok_codes=(0,),
                 program_args=1, check=None):
    """runner.run with resume: skipped when FOLDER's stamp NAME matches (logged as up to date, its
    warnings shown again). OUTPUTS: the paths the stage may write, or a function returning them once
    it has run. CHECK: called after a successful run, before the stamp (raises DriverError on an
    output that must not be trusted). A failing or interrupted stage's outputs are removed: nothing
    half-made is left for a later run to trust. Returns (exit status, stdout, seconds, skipped)."""
    key = stamps.key(argv, inputs, program_args)
    stamp = stamps.lookup(folder, name, key)
    if stamp is not None:
        runner.log.info(f"{stage}: up to date, skipped")
        for w in stamp.get("warnings", []):
            runner.log.warning(stage, iteration, w)
        return stamp.get("status", 0), stamp.get("stdout", ""), 0.0, True
    stamps.forget(folder, name)
    try:
        if not callable(outputs):  # (a function lists what its stage wrote, known only after it ran)
            detach_published(outputs)
        status, out, warnings, seconds = runner.run(stage, argv, iteration, ok_codes)
        if check is not None:
            check()
    except (DriverError, Interrupted, KeyboardInterrupt):
        remove_files(outputs() if callable(outputs) else outputs)
        raise
    stamps.record(folder, name, key, outputs() if callable(outputs) else outputs, status, out, warnings)
    return status, out, seconds, False


# ---------------------------------------------------------------------------------------------
# Files

def load_json(path, what):
    """A JSON file (UTF-8; undecodable bytes replaced, so a message can still name them)."""
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise DriverError(f"{display_path(path)}: cannot read the {what}: {e}")


def load_stage_file(path, what):
    """A stage file in either encoding (formats/README.md), large arrays as plain lists."""
    for formats_dir in (os.path.join(REPO_ROOT, "formats"), os.path.join(REPO_ROOT, "share", "offsetmesh", "formats"),
                        SCRIPT_DIR):
        if os.path.isfile(os.path.join(formats_dir, "stage_file.py")) and formats_dir not in sys.path:
            sys.path.insert(0, formats_dir)
    import stage_file  # formats/stage_file.py: both encodings, plain lists without numpy
    try:
        return stage_file.load(path, as_numpy=False)
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise DriverError(f"{display_path(path)}: cannot read the {what}: {e}")


def write_atomic(path, data):
    tmp = os.path.join(os.path.dirname(path) or ".",
                       f".{os.path.basename(path)}.tmp.{os.getpid()}.{threading.get_ident()}")
    with open(tmp, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode("utf-8"))
    os.replace(tmp, path)


def copy_atomic(src, dst):
    tmp = os.path.join(os.path.dirname(dst) or ".", f".{os.path.basename(dst)}.tmp.{os.getpid()}")
    shutil.copyfile(src, tmp)
    os.replace(tmp, dst)


def publish_file(src, dst):
    """DST (in OUTDIR) becomes SRC's bytes, atomically: a hard link to SRC (no copy, whatever the
    size), or a copy where the file system has no links or DST lies on another one. The iteration
    file and the published one are then one file: every tool writes a new file and renames it
    (never in place), and run_recorded detaches an output before its stage runs, so a later run
    never changes a published result through the link."""
    tmp = os.path.join(os.path.dirname(dst) or ".", f".{os.path.basename(dst)}.tmp.{os.getpid()}")
    try:
        os.remove(tmp)
    except FileNotFoundError:
        pass
    try:
        os.link(src, tmp)
    except OSError:
        copy_atomic(src, dst)
        return
    os.replace(tmp, dst)


def detach_published(paths):
    """Unlinks each of PATHS that has another name (a result published by publish_file): the stage
    about to run writes a new file there, and one writing in place (any solver command) must not
    change the published result of an earlier run."""
    for p in paths:
        try:
            if os.lstat(p).st_nlink > 1:
                os.remove(p)
        except FileNotFoundError:
            pass


def check_solution(solution_path, grid_nodes, what="solution"):
    """A solution for GRID_NODES nodes whose values are all finite and below ABSURD_VALUE; else
    DriverError naming the file and the first bad value."""
    solution = load_stage_file(solution_path, "solution file")
    node_count = solution.get("node_count")
    steps = solution.get("steps") or []
    if node_count != grid_nodes or not steps:
        raise DriverError(f"{display_path(solution_path)}: the {what} has {node_count} nodes, the grid {grid_nodes}: "
                          f"a solution for another grid")
    for s, step in enumerate(steps):
        T = step.get("T") or []
        if len(T) != grid_nodes:
            raise DriverError(f"{display_path(solution_path)}: steps[{s}].T has {len(T)} values, the grid {grid_nodes} nodes")
        for i, v in enumerate(T):
            if not isinstance(v, (int, float)) or not math.isfinite(v) or abs(v) > ABSURD_VALUE:
                raise DriverError(f"{display_path(solution_path)}: steps[{s}] (time {step.get('time')}): T at node {i} is "
                                  f"{v}: the solve blew up (an unstable time step? theta < 1/2 needs a small dt)")
    return solution


# ---------------------------------------------------------------------------------------------
# The output folder

class OutputFolder:
    """OUTDIR as the driver owns it. open(): refuses an OUTDIR that holds an input, takes the lock
    (a second concurrent run is refused), reads the manifest of what earlier runs of a driver wrote.
    claim(NAMES) refuses top-level NAMES that exist but are not in the manifest (the user's files),
    and records them. remove_recorded(NAME) removes only what the manifest lists."""

    def __init__(self, prog, path):
        self.prog = prog
        self.path = path
        self.lock_fd = None
        self.entries = set()

    def open(self, inputs):
        for p in inputs:
            if os.path.exists(self.path) and inside(p, self.path):
                raise DriverError(f"{display_path(p)} lies inside the output folder {display_path(self.path)}: "
                                  f"the driver writes and removes files there; give another -o")
        if os.path.exists(self.path) and not os.path.isdir(self.path):
            raise DriverError(f"{display_path(self.path)}: not a folder")
        os.makedirs(self.path, exist_ok=True)
        for p in inputs:  # the folder may have appeared under a link
            if inside(p, self.path):
                raise DriverError(f"{display_path(p)} lies inside the output folder {display_path(self.path)}: "
                                  f"give another -o")
        lock_path = os.path.join(self.path, LOCK_NAME)
        self.lock_fd = os.open(lock_path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(self.lock_fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as e:
            if e.errno not in (errno.EWOULDBLOCK, errno.EACCES):
                raise
            try:
                holder = os.pread(self.lock_fd, 64, 0).decode("ascii", errors="replace").strip()
            except OSError:
                holder = ""
            os.close(self.lock_fd)
            self.lock_fd = None
            raise DriverError(f"{display_path(self.path)} is in use by another run"
                              + (f" (process {holder})" if holder else "")
                              + f"; wait for it to end or give another -o ({LOCK_NAME} is held)")
        os.ftruncate(self.lock_fd, 0)
        os.pwrite(self.lock_fd, f"{os.getpid()}\n".encode(), 0)
        manifest = os.path.join(self.path, MANIFEST_NAME)
        if os.path.isfile(manifest):
            data = load_json(manifest, "driver manifest")
            if data.get("format") == MANIFEST_FORMAT:
                self.entries = set(data.get("entries", []))
        return self

    def close(self):
        if self.lock_fd is not None:
            os.close(self.lock_fd)
            self.lock_fd = None

    def owned(self, name):
        return name in self.entries

    def check_free(self, names):
        """Refuses NAMES (top-level files or folders the run may write) that exist and no run of a
        driver wrote: they are the user's. Called before anything is written or removed."""
        foreign = [n for n in names if n not in self.entries and os.path.lexists(os.path.join(self.path, n))]
        if foreign:
            raise DriverError(f"{display_path(self.path)}: " + ", ".join(sorted(foreign))
                              + f" already there and not written by a run of {self.prog} (not in {MANIFEST_NAME}); "
                              f"move them away or give another -o")

    def claim(self, names):
        """Records NAMES in the manifest just before they are written (so a run killed while writing
        them still owns them); a foreign one is refused as by check_free."""
        self.check_free(names)
        new = [n for n in names if n not in self.entries]
        if new:
            self.entries.update(new)
            self.save()

    def save(self):
        data = {"format": MANIFEST_FORMAT, "version": MANIFEST_VERSION, "driver": self.prog,
                "entries": sorted(self.entries)}
        write_atomic(os.path.join(self.path, MANIFEST_NAME), json.dumps(data, indent=1) + "\n")

    def remove_recorded(self, name):
        """Removes OUTDIR/NAME (a file or a folder) when the manifest lists it; keeps it listed."""
        if name not in self.entries:
            return
        p = os.path.join(self.path, name)
        if os.path.isdir(p) and not os.path.islink(p):
            shutil.rmtree(p)
        elif os.path.lexists(p):
            os.remove(p)

    def listed(self, predicate):
        return sorted(n for n in self.entries if predicate(n))


def iteration_number(name):
    return int(name[5:]) if name.startswith("iter-") and name[5:].isdigit() else None


# ---------------------------------------------------------------------------------------------
# Regions

def prepare_iteration_regions(first_regions, regions_dir, index):
    """Later iterations with a fixed boundary mesh the same boundary files: copy the index and them."""
    os.makedirs(regions_dir, exist_ok=True)
    shutil.copy2(os.path.join(first_regions, "index.json"), os.path.join(regions_dir, "index.json"))
    for r in index["regions"]:
        shutil.copy2(os.path.join(first_regions, r["boundary"]), os.path.join(regions_dir, r["boundary"]))


def mesh_regions(runner, stamps, iter_dir, regions_dir, index, mesh2d_args, density, jobs, iteration):
    """mesh2d on every region of INDEX, JOBS at a time, with MESH2D_ARGS (and --density DENSITY);
    returns (wall seconds, regions skipped as up to date)."""
    mesh2d = require_tool("mesh2d")
    start = time.monotonic()

    def one(region):
        boundary = os.path.join(regions_dir, region["boundary"])
        mesh = os.path.join(regions_dir, region["mesh"])
        argv = [mesh2d, boundary, "-o", mesh] + (["--density", density] if density else []) + list(mesh2d_args)
        return run_recorded(runner, stamps, iter_dir, f"mesh2d-region-{region['id']}",
                            f"mesh2d (region {region['id']}, {region.get('name', '')})", argv,
                            [boundary] + ([density] if density else []), [mesh], iteration=iteration)

    outcomes = run_parallel(one, index["regions"], jobs)
    errors, skipped, interrupted = [], 0, None
    for result, error in outcomes:
        if isinstance(error, DriverError):
            errors.append(str(error))
        elif isinstance(error, Interrupted):
            interrupted = error
        elif error is not None:
            raise error
        else:
            skipped += 1 if result[3] else 0
    if interrupted is not None:
        raise interrupted
    if errors:
        raise DriverError("\n".join(errors))
    return time.monotonic() - start, skipped


def run_parallel(fn, items, jobs):
    """FN on every item, JOBS at a time (one item: on this thread, no thread started); returns
    [(result, exception)] in ITEMS' order. Plain threads: concurrent.futures costs its import on
    every run of the driver."""
    items = list(items)
    outcomes = [(None, None)] * len(items)
    next_item = iter(range(len(items)))
    lock = threading.Lock()

    def worker():
        while True:
            with lock:
                k = next(next_item, None)
            if k is None:
                return
            try:
                outcomes[k] = (fn(items[k]), None)
            except BaseException as e:  # handed to the caller in ITEMS' order
                outcomes[k] = (None, e)

    threads = [threading.Thread(target=worker) for _ in range(min(max(1, jobs), len(items)) - 1)]
    for t in threads:
        t.start()
    stopped = None
    try:
        worker()
    except Interrupted as e:  # a signal between two items
        stopped = e
    for t in threads:  # every stage has ended (a signal stops them) before the caller goes on
        while t.is_alive():
            try:
                t.join()
            except Interrupted as e:
                stopped = e
    if stopped is not None:
        raise stopped
    return outcomes


def signal_exit_status(signum):
    return 128 + signum
