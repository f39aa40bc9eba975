#!/usr/bin/python3
"""Plot an hdrive run log (docs/log-format.md) as the report's chapter 4 figures.

Writes, into --out DIR:
  states.png          r_x, r_y with their references, their rates, theta and theta-dot
                      (like Figures 4.1 / 4.3: reference dotted, run solid)
  errors_currents.png tracking errors e_r_x, e_r_y and the currents i_x, i_y1, i_y2
                      (like Figures 4.2 / 4.4)
  servo_errors.png    servo errors e_x, e_y1, e_y2, only if the log has servo_telemetry
  spectrum.png        the residual motion's Welch spectrum (like Figure A.9), only with
                      --spectrum CSV (written by `hdrive log spectrum --csv` or `hdrive log plot`):
                      one curve per column, the marked frequencies as vertical lines

Tables and columns read (IDL field names, SI units):
  plant_truth           t, r_x, r_y, theta, r_x_dot, r_y_dot, theta_dot, i_x, i_y1, i_y2
  supervisor_telemetry  t, r_x_ref, r_y_ref, r_x_ref_dot, r_y_ref_dot, e_r_x, e_r_y
  servo_telemetry       t, e_x, e_y1, e_y2 (optional table)

Exit codes: 0 done, 2 bad input (unreadable file, missing table or column, bad arguments),
3 matplotlib missing. Uses the system interpreter (/usr/bin/python3) because the Debian
packages python3-matplotlib and python3-numpy provide the plotting.
"""

import argparse
import math
import os
import sqlite3
import sys

PLANT = ("plant_truth",
         ["t", "r_x", "r_y", "theta", "r_x_dot", "r_y_dot", "theta_dot", "i_x", "i_y1", "i_y2"])
SUPERVISOR = ("supervisor_telemetry",
              ["t", "r_x_ref", "r_y_ref", "r_x_ref_dot", "r_y_ref_dot", "e_r_x", "e_r_y"])
SERVO = ("servo_telemetry", ["t", "e_x", "e_y1", "e_y2"])

# Units used when a log's _columns table does not give one (the IDL's units).
DEFAULT_UNITS = {
    "t": "s", "r_x": "m", "r_y": "m", "theta": "rad", "r_x_dot": "m/s", "r_y_dot": "m/s",
    "theta_dot": "rad/s", "i_x": "A", "i_y1": "A", "i_y2": "A", "e_r_x": "m", "e_r_y": "m",
    "e_x": "m", "e_y1": "m", "e_y2": "m",
}


class InputError(Exception):
    """A problem with the log file: reported on stderr, exit code 2."""


def load_matplotlib():
    """pyplot on the Agg backend, or exit 3 with the package to install."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as error:
        sys.stderr.write(
            "plot_run.py: matplotlib is not available (%s).\n"
            "Install the Debian package: sudo apt-get install python3-matplotlib python3-numpy\n"
            "and run the script with the system interpreter: /usr/bin/python3 %s ...\n"
            % (error, sys.argv[0]))
        sys.exit(3)
    return plt


class RunLog:
    """Read-only access to the tables of one run log."""

    def __init__(self, path):
        if not os.path.isfile(path):
            raise InputError("%s: no such file" % path)
        self.path = path
        try:
            self.db = sqlite3.connect("file:%s?mode=ro" % path, uri=True)
            self.tables = {row[0] for row in self.db.execute(
                "SELECT name FROM sqlite_master WHERE type='table'")}
        except sqlite3.DatabaseError as error:
            raise InputError("%s: not a SQLite run log (%s)" % (path, error))

    def has(self, table):
        return table in self.tables

    def units(self, table):
        """Column name -> unit from _columns, falling back to DEFAULT_UNITS."""
        units = dict(DEFAULT_UNITS)
        if self.has("_columns"):
            for name, unit in self.db.execute(
                    "SELECT name, unit FROM _columns WHERE topic = ?", (table,)):
                if unit:
                    units[name] = unit
        return units

    def read(self, table, columns):
        """Dict column -> list of floats (NULL, i.e. a logged NaN, as nan)."""
        if not self.has(table):
            raise InputError("%s: no table '%s' (tables: %s)"
                             % (self.path, table, ", ".join(sorted(self.tables)) or "none"))
        present = [row[1] for row in self.db.execute('PRAGMA table_info("%s")' % table)]
        missing = [c for c in columns if c not in present]
        if missing:
            raise InputError("%s: table '%s' lacks column(s) %s"
                             % (self.path, table, ", ".join(missing)))
        select = "SELECT %s FROM \"%s\" ORDER BY rowid" % (
            ", ".join('"%s"' % c for c in columns), table)
        data = {c: [] for c in columns}
        for row in self.db.execute(select):
            for name, value in zip(columns, row):
                data[name].append(math.nan if value is None else float(value))
        if not data["t"]:
            raise InputError("%s: table '%s' has no rows" % (self.path, table))
        return data


    def changes(self):
        """Live parameter changes (parameter_change, docs/parameters.md) as (t, text), one per
        time (the changes of one instant on separate lines), by time."""
        if not self.has("parameter_change"):
            return []
        rows = self.db.execute("SELECT t, service, name, old_value, new_value FROM parameter_change ORDER BY t, rowid")
        marks = []
        for t, service, name, old, new in rows:
            text = "%s.%s %g -> %g" % (service, name, old, new)
            if marks and marks[-1][0] == t:
                marks[-1] = (t, marks[-1][1] + "\n" + text)
            else:
                marks.append((t, text))
        return marks


def mark_changes(axes, changes):
    """A dashed vertical line on every axis at each parameter change, its text on the first axis."""
    for t, text in changes:
        for ax in axes:
            ax.axvline(t, color="tab:red", linestyle="--", linewidth=0.8, alpha=0.7)
        axes[0].annotate(text, xy=(t, 1.0), xycoords=("data", "axes fraction"), rotation=90, fontsize="x-small",
                         color="tab:red", va="top", ha="right")


def label(name, units):
    return "%s [%s]" % (name, units.get(name, "-"))


def finish(plt, fig, axes, path, title, changes=()):
    mark_changes(axes, changes)
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize="small")
        if ax.get_subplotspec().is_last_row():
            ax.set_xlabel("t [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_states(plt, plant, sup, units, path, changes=()):
    fig, grid = plt.subplots(3, 2, figsize=(11, 8.5), sharex=True)
    rows = [("r_x", "r_x_ref"), ("r_y", "r_y_ref"), ("r_x_dot", "r_x_ref_dot"),
            ("r_y_dot", "r_y_ref_dot"), ("theta", None), ("theta_dot", None)]
    axes = list(grid.flat)
    for ax, (state, ref) in zip(axes, rows):
        ax.plot(plant["t"], plant[state], "-", label=state)
        if ref is not None:
            ax.plot(sup["t"], sup[ref], ":", color="k", label=ref)
        ax.set_ylabel(label(state, units))
    finish(plt, fig, axes, path, "States (reference dotted)", changes)


def plot_errors_currents(plt, plant, sup, units, path, changes=()):
    fig, grid = plt.subplots(2, 2, figsize=(11, 6.5), sharex=True)
    axes = list(grid.flat)
    for ax, name in zip(axes[:2], ("e_r_x", "e_r_y")):
        ax.plot(sup["t"], sup[name], "-", label=name)
        ax.set_ylabel(label(name, units))
    axes[2].plot(plant["t"], plant["i_x"], "-", label="i_x")
    axes[2].set_ylabel(label("i_x", units))
    for name in ("i_y1", "i_y2"):
        axes[3].plot(plant["t"], plant[name], "-", label=name)
    axes[3].set_ylabel("i_y1, i_y2 [%s]" % units.get("i_y1", "-"))
    finish(plt, fig, axes, path, "Tracking errors (measured - reference) and currents", changes)


def plot_servo_errors(plt, servo, units, path, changes=()):
    fig, grid = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    axes = list(grid.flat)
    for ax, name in zip(axes, ("e_x", "e_y1", "e_y2")):
        ax.plot(servo["t"], servo[name], "-", label=name)
        ax.set_ylabel(label(name, units))
    finish(plt, fig, axes, path, "Servo errors (set-point - measured)", changes)


def read_spectrum(path):
    """(header text, [(label, Hz)], {column: [values]}) from a `hdrive log spectrum --csv` file."""
    info, marks, names, data = "", [], None, None
    try:
        with open(path) as f:
            for line in f:
                line = line.strip()
                if line.startswith("# mark,"):
                    _, name, hz = line.split(",", 2)
                    marks.append((name, float(hz)))
                elif line.startswith("#"):
                    info = line.lstrip("# ")
                elif names is None:
                    names = line.split(",")
                    data = {n: [] for n in names}
                elif line:
                    for n, v in zip(names, line.split(",")):
                        data[n].append(float(v))
    except (OSError, ValueError) as error:
        raise InputError("%s: not a spectrum CSV (%s)" % (path, error))
    if not names or names[0] != "f" or len(names) < 2 or not data["f"]:
        raise InputError("%s: no 'f,COLUMN...' header with rows" % path)
    return info, marks, data


def plot_spectrum(plt, spectrum, units, path):
    info, marks, data = spectrum
    columns = [n for n in data if n != "f"]
    fig, grid = plt.subplots(len(columns), 1, figsize=(9, 2.4 * len(columns) + 1), sharex=True,
                             squeeze=False)
    axes = list(grid.flat)
    # DC is the removed mean: left out so the log scales show the band (log f spreads the
    # harmonics' marks as Figure A.9's do).
    f = data["f"][1:]
    for ax, name in zip(axes, columns):
        ax.loglog(f, [max(p, 1e-300) for p in data[name][1:]], "-", label=name)
        ax.set_ylabel("%s [%s^2/Hz]" % (name, units.get(name, "-")))
        for k, (what, hz) in enumerate(marks):
            mode = what.startswith("mode")
            ax.axvline(hz, color="r" if mode else "0.6", linestyle="--" if mode else ":",
                       linewidth=1.0 if mode else 0.7,
                       label=("%s %.4g Hz" % (what, hz)) if mode or k == 0 else None)
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize="small")
    axes[-1].set_xlabel("f [Hz]")
    fig.suptitle("Welch power spectrum: " + info, fontsize="small")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(
        description="Plot an hdrive run log (SQLite, docs/log-format.md) as PNG figures: "
                    "states.png, errors_currents.png and, if servo_telemetry is logged, "
                    "servo_errors.png; live parameter changes (parameter_change) are marked "
                    "with dashed red lines.",
        epilog="Exit codes: 0 done, 2 bad input or arguments, 3 matplotlib missing "
               "(Debian package python3-matplotlib).")
    parser.add_argument("file", metavar="FILE", help="run log written by hdrive (SQLite)")
    parser.add_argument("--out", metavar="DIR", required=True,
                        help="directory for the PNG files (created if missing)")
    parser.add_argument("--spectrum", metavar="CSV",
                        help="also draw spectrum.png from this `hdrive log spectrum --csv` file")
    args = parser.parse_args(argv)

    try:
        log = RunLog(args.file)
        plant = log.read(*PLANT)
        sup = log.read(*SUPERVISOR)
        servo = log.read(*SERVO) if log.has(SERVO[0]) else None
        changes = log.changes()
        spectrum = read_spectrum(args.spectrum) if args.spectrum else None
    except InputError as error:
        sys.stderr.write("plot_run.py: %s\n" % error)
        return 2

    plt = load_matplotlib()
    os.makedirs(args.out, exist_ok=True)
    units = log.units(PLANT[0])
    units.update(log.units(SUPERVISOR[0]))
    written = [os.path.join(args.out, "states.png"), os.path.join(args.out, "errors_currents.png")]
    plot_states(plt, plant, sup, units, written[0], changes)
    plot_errors_currents(plt, plant, sup, units, written[1], changes)
    if servo is not None:
        written.append(os.path.join(args.out, "servo_errors.png"))
        plot_servo_errors(plt, servo, log.units(SERVO[0]), written[-1], changes)
    if spectrum is not None:
        written.append(os.path.join(args.out, "spectrum.png"))
        spectrum_units = dict(units)
        for table in ("measured_state", "servo_telemetry"):
            spectrum_units.update(log.units(table))
        plot_spectrum(plt, spectrum, spectrum_units, written[-1])
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
