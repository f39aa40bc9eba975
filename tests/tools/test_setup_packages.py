#!/usr/bin/python3
"""scripts/setup installs everything the project's scripts and tests use (offline, no network).

Every Python file and python-shebang script under tests/, scripts/, bench/ and services/: each
top-level module it imports (ast), except the project's own, must come from a Debian package that
scripts/setup's packages=(...) lists or pulls in (first alternative of Depends/Pre-Depends,
recursively, read from the dpkg database) or that a minbase root has (Essential or Priority
required). A module found where no package owns it (pip, a hand install, a pyenv) fails, as does
one that cannot be found at all. Standard-library modules are checked the same way (Debian splits
some out, e.g. tkinter, distutils); only those absent on this platform (msvcrt, ...) are skipped.
Shell scripts' external commands and constant subprocess command names are checked too where they
resolve in /usr/sbin:/usr/bin:/sbin:/bin (a heuristic: words that resolve nowhere are ignored).

Usage: test_setup_packages.py REPO [--setup FILE]   (FILE: check another package list, e.g. an
edited copy of scripts/setup, to see this test fail)."""

import argparse
import ast
import importlib.util
import os
import re
import shutil
import subprocess
import sys

SCANNED = ("tests", "scripts", "bench", "services")
DEBIAN_PATH = "/usr/sbin:/usr/bin:/sbin:/bin"
# Words that start a shell command without being one: the command follows them.
SHELL_PREFIXES = {"exec", "sudo", "env", "nohup", "time", "command", "builtin", "!"}
ADD = "add %s to packages=(...) in scripts/setup"


def setup_packages(setup):
    text = open(setup, encoding="utf-8").read()
    m = re.search(r"^packages=\((.*?)^\)", text, re.M | re.S)
    if not m:
        sys.exit(f"FAIL: no packages=( ... ) array in {setup}")
    return [w for line in m.group(1).splitlines() for w in line.split("#", 1)[0].split()]


def project_files(repo):
    """(python files, shell files) under the scanned folders, by extension or shebang."""
    py, sh = [], []
    for top in SCANNED:
        for d, dirs, files in os.walk(os.path.join(repo, top)):
            dirs[:] = [x for x in dirs if x != "__pycache__" and not x.startswith(".")]
            for f in sorted(files):
                p = os.path.join(d, f)
                try:
                    with open(p, "rb") as fh:
                        first = fh.readline()
                except OSError:
                    continue
                shebang = first.decode("utf-8", "replace") if first.startswith(b"#!") else ""
                if f.endswith(".py") or "python" in shebang:
                    py.append(p)
                elif f.endswith(".sh") or re.search(r"\b(ba)?sh\b", shebang):
                    sh.append(p)
    return py, sh


def own_modules(repo):
    """Module names the project defines itself (a .py file or a package folder anywhere in it)."""
    names = set()
    for d, dirs, files in os.walk(repo):
        dirs[:] = [x for x in dirs if not x.startswith(".") and not x.startswith("build")]
        names.update(f[:-3] for f in files if f.endswith(".py"))
        if "__init__.py" in files:
            names.add(os.path.basename(d))
    return names


def imports(path):
    """{top-level module: first line importing it} (absolute imports only)."""
    tree = ast.parse(open(path, encoding="utf-8").read(), path)
    found = {}
    for n in ast.walk(tree):
        if isinstance(n, ast.Import):
            names = [a.name for a in n.names]
        elif isinstance(n, ast.ImportFrom) and n.level == 0 and n.module:
            names = [n.module]
        else:
            continue
        for name in names:
            found.setdefault(name.split(".")[0], n.lineno)
    return found


def subprocess_commands(path):
    """{command: line} for subprocess/os calls whose program is a constant string."""
    tree = ast.parse(open(path, encoding="utf-8").read(), path)
    found = {}
    for n in ast.walk(tree):
        if not (isinstance(n, ast.Call) and isinstance(n.func, ast.Attribute) and isinstance(n.func.value, ast.Name)
                and n.func.value.id == "subprocess" and n.args):
            continue
        a = n.args[0]
        if isinstance(a, (ast.List, ast.Tuple)) and a.elts and isinstance(a.elts[0], ast.Constant):
            a = a.elts[0]
        if isinstance(a, ast.Constant) and isinstance(a.value, str) and a.value.split():
            found.setdefault(a.value.split()[0], n.lineno)
    return found


def shell_commands(path):
    """{command: line}: the first word of every simple command (heuristic, see the docstring)."""
    found, heredoc = {}, None
    functions = set(re.findall(r"^\s*(?:function\s+)?([A-Za-z_][\w-]*)\s*\(\)", open(path).read(), re.M))
    for lineno, line in enumerate(open(path, encoding="utf-8"), 1):
        if heredoc:
            if line.strip() == heredoc:
                heredoc = None
            continue
        m = re.search(r"<<-?\s*['\"]?(\w+)['\"]?", line)
        if m:
            heredoc = m.group(1)
        line = re.sub(r"(^|\s)#.*", "", line)
        for segment in re.split(r"&&|\|\||[;|&({}`]|\$\(|\b(?:then|do|else|elif|if|while|until)\b", line):
            words = segment.split()
            while words and (words[0] in SHELL_PREFIXES or re.match(r"^\w+=", words[0])):
                words.pop(0)
            if words and re.fullmatch(r"/?[\w./+-]+", words[0]) and words[0] not in functions:
                found.setdefault(words[0], lineno)
    return found


def dpkg_database():
    """{package: (roots?, provides, first alternatives of Pre-Depends and Depends)} of installed packages."""
    fmt = "${Package}\t${db:Status-Abbrev}\t${Essential}\t${Priority}\t${Provides}\t${Pre-Depends}, ${Depends}\n"
    out = subprocess.run(["dpkg-query", "-W", "-f=" + fmt], capture_output=True, text=True, check=True).stdout
    db = {}
    for line in out.splitlines():
        name, status, essential, priority, provides, depends = line.split("\t")
        if not status.startswith("ii"):
            continue
        first = [clause.split("|")[0] for clause in depends.split(",") if clause.strip()]
        db[name] = (essential == "yes" or priority == "required",
                    {bare(p) for p in provides.split(",") if p.strip()}, [bare(d) for d in first])
    return db


def bare(dep):
    """'python3:any (>= 3.11~)' -> 'python3'."""
    return dep.strip().split(" ")[0].split("(")[0].split(":")[0]


def closure(roots, db):
    """{package: how it is reached} over the first alternatives of Depends, through installed
    providers for virtual packages (all of them: apt picks one, this cannot know which)."""
    providers = {}
    for name, (_, provides, _) in db.items():
        for v in provides:
            providers.setdefault(v, []).append(name)
    reached, todo = {}, [(r, why) for r, why in roots]
    while todo:
        name, why = todo.pop()
        for real in ([name] if name in db else providers.get(name, [])):
            if real in reached:
                continue
            reached[real] = why
            todo.extend((d, f"{why} -> {d}") for d in db[real][2])
    return reached


def aliases(path):
    """The names dpkg may know a file by: merged /usr makes /bin/ip, /usr/bin/ip, /sbin/ip and
    /usr/sbin/ip one file (a symlink), and dpkg records only the name the package shipped."""
    names = set()
    for p in (path, os.path.realpath(path)):
        names.add(p)
        m = re.match(r"^(/usr)?(/(?:s?bin|lib\w*)/.*)", p)
        if m:
            names.update({m.group(2), "/usr" + m.group(2)})
    if re.match(r"^(/usr)?/s?bin/", path):
        names.update({re.sub(r"^(/usr)?/s?bin/", d, path) for d in ("/bin/", "/sbin/", "/usr/bin/", "/usr/sbin/")})
    return names


def owners(paths):
    """{path: [packages]} by dpkg -S (one call, over every alias); a path no package owns is absent."""
    asked = {a: p for p in paths for a in aliases(p)}
    if not asked:
        return {}
    out = subprocess.run(["dpkg-query", "-S", *sorted(asked)], capture_output=True, text=True).stdout
    found = {}
    for line in out.splitlines():
        if line.startswith("diversion ") or ": " not in line:
            continue
        pkgs, alias = line.split(": ", 1)
        if alias in asked:
            found.setdefault(asked[alias], []).extend(p.strip().split(":")[0] for p in pkgs.split(","))
    return found


def module_location(name):
    """A file or folder of the module as this interpreter would import it, '' for one built into
    the interpreter, None when it cannot be found."""
    try:
        spec = importlib.util.find_spec(name)
    except (ImportError, ValueError):
        return None
    if spec is None:
        return None
    if spec.origin and spec.has_location:
        return spec.origin
    if spec.submodule_search_locations:  # a namespace package
        return list(spec.submodule_search_locations)[0]
    return ""  # built-in or frozen: part of the interpreter


def debian_candidate(names):
    """The first of python3-NAME (lower case, _ -> -) that apt knows here, offline."""
    for n in names:
        pkg = "python3-" + n.lower().replace("_", "-")
        if subprocess.run(["apt-cache", "show", "--no-all-versions", pkg], capture_output=True).returncode == 0:
            return pkg
    return None


def distributions(module):
    """The pip distributions that installed a module (a hint for the package name)."""
    import importlib.metadata
    try:
        return importlib.metadata.packages_distributions().get(module, [])
    except Exception:  # noqa: BLE001 (only a hint for the message)
        return []


def users(where, repo):
    return ", ".join(f"{os.path.relpath(p, repo)}:{line}" for p, line in sorted(where)[:4])


def main():
    if sys.executable != "/usr/bin/python3":  # modules are looked up as the tests import them (CMake's python3)
        os.execv("/usr/bin/python3", ["/usr/bin/python3", *sys.argv])
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("repo")
    ap.add_argument("--setup", help="the set-up script to read (default REPO/scripts/setup)")
    args = ap.parse_args()
    repo = os.path.abspath(args.repo)
    setup = args.setup or os.path.join(repo, "scripts", "setup")
    listed = setup_packages(setup)
    db = dpkg_database()
    failures = []
    not_installed = [p for p in listed if p not in db]
    for p in not_installed:
        failures.append(f"scripts/setup lists {p}, which is not installed here, so its dependencies "
                        "cannot be read: run scripts/setup first")
    base = [(n, "base system (Essential/required)") for n, (root, _, _) in db.items() if root]
    reached = closure([(p, f"{p} (listed in scripts/setup)") for p in listed] + base, db)

    py, sh = project_files(repo)
    own = own_modules(repo)
    modules, commands = {}, {}
    for path in py:
        for name, line in imports(path).items():
            if name not in own:
                modules.setdefault(name, []).append((path, line))
        for name, line in subprocess_commands(path).items():
            commands.setdefault(name, []).append((path, line))
    for path in sh:
        for name, line in shell_commands(path).items():
            commands.setdefault(name, []).append((path, line))

    located = {}
    for name, where in sorted(modules.items()):
        loc = module_location(name)
        if loc is None and name not in sys.stdlib_module_names:  # (a stdlib one: another platform's, msvcrt...)
            pkg = debian_candidate([name])
            failures.append(f"module '{name}' (imported by {users(where, repo)}) cannot be found by {sys.executable}: "
                            + (ADD % pkg if pkg else "no python3-" + name.lower().replace("_", "-")
                               + " package is known to apt here; find the Debian package that provides it"))
        elif loc:
            located[name] = loc
    builtin_words = set(subprocess.run(["bash", "-c", "compgen -b -k"], capture_output=True, text=True).stdout.split())
    found_commands = {}
    for name in sorted(commands):
        if name in builtin_words or ("/" in name and not name.startswith("/")):
            continue  # a builtin or keyword, or a path relative to the project (its own scripts)
        path = name if name.startswith("/") else shutil.which(name, path=DEBIAN_PATH)
        if path and os.path.isfile(path) and not path.startswith(repo):
            found_commands[name] = path
    owned = owners(set(located.values()) | set(found_commands.values()))

    print(f"{len(py)} Python and {len(sh)} shell files; {len(listed)} packages listed in "
          f"{os.path.relpath(setup, repo)}, {len(reached)} with their dependencies and the base system")
    checked = [("module", n, f"imported by {users(modules[n], repo)}", p) for n, p in sorted(located.items())]
    checked += [("command", n, f"run by {users(commands[n], repo)}", p) for n, p in sorted(found_commands.items())]
    for kind, name, used, path in checked:
        pkgs = sorted(set(owned.get(path, [])))
        covered = [p for p in pkgs if p in reached]
        if covered:
            if kind == "module" and name not in sys.stdlib_module_names:
                print(f"  module {name}: {covered[0]}, via {reached[covered[0]]}")
        elif pkgs:
            failures.append(f"{kind} '{name}' ({used}) is {path} from the Debian package {' / '.join(pkgs)}, "
                            f"which scripts/setup neither lists nor pulls in: {ADD % pkgs[0]}")
        else:
            pkg = debian_candidate([name, *distributions(name)]) if kind == "module" else None
            fix = (f"{pkg}, which scripts/setup installs, is shadowed by it: remove that install" if pkg in reached
                   else ADD % pkg if pkg else "find the Debian package that provides it and add it to scripts/setup")
            failures.append(f"{kind} '{name}' ({used}) is {path}, which no Debian package owns "
                            f"(pip or a hand install): {fix}")
    for f in failures:
        print("FAIL:", f)
    if not failures:
        print(f"PASS: {len(located)} modules and {len(found_commands)} commands, all from packages scripts/setup "
              "installs")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
