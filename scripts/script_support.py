"""Shared by the Python scripts: one clear message instead of a traceback
when a module is missing. The scripts run with Debian's /usr/bin/python3,
which gets numpy, h5py and matplotlib from apt (scripts/setup.sh); another
python3 first on PATH (pyenv, a venv) may lack them."""
import importlib
import os
import sys

APT_PACKAGES = {"numpy": "python3-numpy", "h5py": "python3-h5py", "matplotlib": "python3-matplotlib"}


def import_or_exit(name):
    """The module `name`, or exit 2 naming the apt package that provides it
    (the status of the scripts' other usage errors, as argparse's)."""
    try:
        return importlib.import_module(name)
    except ImportError:
        script = os.path.basename(sys.argv[0])
        package = APT_PACKAGES.get(name, "python3-" + name)
        other = "" if sys.executable == "/usr/bin/python3" else ", or run the script with /usr/bin/python3"
        print(f"{script}: error: the Python module '{name}' is missing for {sys.executable}; "
              f"install it with 'sudo apt-get install {package}'{other}", file=sys.stderr)
        sys.exit(2)


def read_run_record(directory):
    """(run, timing): the run.json and timing.json cubefsi writes into its
    output directory at the end of a run (docs/output.md, "Run record")."""
    import json
    records = []
    for name in ("run.json", "timing.json"):
        path = os.path.join(directory, name)
        try:
            with open(path) as f:
                records.append(json.load(f))
        except (OSError, ValueError) as e:
            raise RuntimeError(f"cannot read the run record {path}: {e}") from e
    return records[0], records[1]


# The benchmark tables group the step's stages (timing.json names them one by
# one, in step order) into the columns they have always had; the
# velocity-gradient model's stages (solid_model.deformation) fall into the same.
# The rows of the per-stage tables: a label and the stages it sums, by the
# stable ids of timing.json (never by the stages' display labels). A stage a
# run does not have (the velocity-gradient model's, contact's) adds 0.
STAGE_ROWS = {
    "fluid predictor + correction": ["predictor", "correction"],
    "pressure Poisson": ["poisson"],
    "particles (velocity, AB2)": ["particle_velocity", "velocity_gradient", "cauchy_green", "particle_move"],
    "particle migration": ["migration"],
    "solid update (X, F, sigma, phi)": ["reference_map_to_cells", "deformation_gradient", "particle_stress",
                                        "contact", "solid_to_mesh", "poisson_coefficients"],
    "I/O (monitors, snapshots, checkpoints)": ["io"],
}


def stage_seconds(timing, kind="seconds_max"):
    """{key: seconds} of a timing.json, `kind` seconds_max or seconds_mean:
    every stage under its id, and every STAGE_ROWS row under its label (a
    row's max is the sum of its stages' maxima: an upper bound of the slowest
    rank's time). A timing.json of a build from before the ids keys its
    stages by label, and its rows are then 0: compare such a build by its
    wall time."""
    seconds = {stage.get("id", stage["name"]): stage[kind] for stage in timing["stages"]}
    for row, ids in STAGE_ROWS.items():
        seconds[row] = sum(seconds.get(i, 0.0) for i in ids)
    return seconds


def communication_per_step(timing, kind="max"):
    """{counter name: per-step value} of a timing.json, `kind` max or mean."""
    return {row["name"]: row[kind] for row in timing["communication_per_step"]}


def read_monitors(path):
    """monitors.csv as {column: list of floats}."""
    import csv
    with open(path) as f:
        reader = csv.reader(line for line in f if line.strip() and not line.startswith("#"))
        header = [h.strip() for h in next(reader)]
        columns = {h: [] for h in header}
        for row in reader:
            for h, value in zip(header, row):
                columns[h].append(float(value))
    return columns


# ---------------------------------------------------------------- running cubefsi
# The one place where a cubefsi command line is put together: validate.py's
# benchmarks and studies (through Runner), scripts/bench/ (through
# cubefsi_command, timing the bare process themselves) and the printable
# commands of the pages (user_command).

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NICE = 10  # the niceness of the verification runs (hours long; the machine stays usable)


# As scripts/env.sh: Open MPI refuses root unless told. The yield of waiting
# ranks is left to Open MPI (on only when oversubscribed); forcing it on for
# every job slows 2 ranks on 2 cores (docs/benchmarks.md).
if os.geteuid() == 0:
    os.environ.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    os.environ.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")


def default_exe():
    """CUBEFSI_BUILD/app/cubefsi, CUBEFSI_BUILD defaulting to the checkout's build/."""
    return os.path.join(os.environ.get("CUBEFSI_BUILD", os.path.join(ROOT, "build")), "app", "cubefsi")


def case_path(case):
    """A case file: a path as it is, a bare name (soft_disc_cavity.yaml) in cases/."""
    return case if os.path.dirname(case) else os.path.join(ROOT, "cases", case)


def mpirun_prefix(ranks, nice=None, oversubscribe=True):
    """[nice -n N] mpirun -n ranks [--oversubscribe when ranks exceed the
    cores]; [] (the executable alone) for ranks None."""
    cmd = ["nice", "-n", str(nice)] if nice is not None else []
    if ranks is None:
        return cmd
    cmd += ["mpirun", "-n", str(ranks)]
    if oversubscribe and ranks > (os.cpu_count() or 1):
        cmd.append("--oversubscribe")
    return cmd


def _case_words(exe, case, sets):
    return [exe, case] + [w for s in sets for w in ("--set", s)]


def cubefsi_command(exe, case, directory, sets, ranks, nice=NICE, quiet=True):
    """The argument list of a run of `case` into `directory` (overwriting a
    previous run there), each of `sets` a --set after the output directory's."""
    words = _case_words(exe, case_path(case), ["output.directory=" + directory, "output.overwrite=true"] + list(sets))
    return mpirun_prefix(ranks, nice) + words[:2] + (["--quiet"] if quiet else []) + words[2:]


def user_command(ranks, case, sets):
    """The command line a user would type for the run of cubefsi_command
    (no nice, --quiet or output directory; no mpirun for one rank)."""
    import shlex
    prefix = mpirun_prefix(ranks, oversubscribe=False) if ranks and ranks > 1 else []
    return " ".join(prefix + [shlex.quote(w) for w in _case_words("cubefsi", "cases/" + os.path.basename(case), sets)])


class Failed(Exception):
    """A run that did not finish (its output is in the message)."""


def finished_run(directory, statuses=("finished",)):
    """The run record of a run in `directory` whose status is one of
    `statuses`, else None."""
    try:
        record = read_run_record(directory)[0]
    except RuntimeError:
        return None
    return record if record.get("status") in statuses else None


class RunResult:
    """A run of Runner.run_process: its directory, the user's command, the
    finished subprocess (None when reused), the wall seconds around it."""

    def __init__(self, directory, command, process, seconds):
        self.directory, self.command, self.process, self.seconds = directory, command, process, seconds

    @property
    def reused(self):
        return self.process is None

    @property
    def stdout(self):
        return self.process.stdout if self.process else ""


class Runner:
    """Starts `cubefsi cases/X.yaml --set ...` under mpirun (niced), one
    output directory WORK/tag per run, and gives the commands for the pages.

    ranks: MPI ranks of a run (a run may ask for others); extra: --set of
    every run, after the run's own (validate.py --set); out: where the
    pages and plots go; reuse: take a run whose directory already holds a
    finished run.json instead of running it again (from an earlier call
    with the same options); options: the parsed command line, for the
    studies' own options."""

    def __init__(self, ranks, work, exe, extra=(), out=None, reuse=False, options=None, nice=NICE):
        self.ranks = ranks
        self.work = work
        self.exe = exe
        self.extra = list(extra)
        self.out = out
        self.reuse = reuse
        self.options = options
        self.nice = nice
        self.last = None  # the latest run's output directory

    def command_text(self, case, sets, ranks=None):
        """The command as a user would type it (the output directory left out)."""
        return user_command(ranks or self.ranks, case, list(sets))

    def run_process(self, tag, case, sets, ranks=None, accept=(0,), reusable=("finished",), reuse_check=None):
        """Runs the case into WORK/tag with `ranks` (default the runner's);
        raises Failed when cubefsi's exit status is not in `accept`. With
        reuse, a directory whose run.json has a status in `reusable` (and
        passes reuse_check(run record) if given) is taken as it is."""
        ranks = ranks or self.ranks
        directory = os.path.join(self.work, tag)
        sets = list(sets) + self.extra
        command = self.command_text(case, sets, ranks)
        record = finished_run(directory, reusable) if self.reuse else None
        if record and (reuse_check is None or reuse_check(record)):
            print(f"  reuse {tag}: {command}", flush=True)
            self.last = directory
            return RunResult(directory, command, None, None)
        import subprocess
        import time
        print(f"  run {tag}: {command}", flush=True)
        start = time.time()
        out = subprocess.run(cubefsi_command(self.exe, case, directory, sets, ranks, self.nice),
                             capture_output=True, text=True, check=False)
        seconds = time.time() - start
        if out.returncode not in accept:
            lines = (out.stdout + out.stderr).splitlines()
            why = [line for line in lines if "error" in line] or lines[-1:] or ["no output"]
            raise Failed(f"{tag}: exit {out.returncode}: {why[0]}")
        print(f"    done in {seconds:.0f} s", flush=True)
        self.last = directory
        return RunResult(directory, command, out, seconds)

    def run(self, tag, case, sets, **kwargs):
        """run_process's (directory, command text)."""
        r = self.run_process(tag, case, sets, **kwargs)
        return r.directory, r.command
