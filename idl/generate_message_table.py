#!/usr/bin/env python3
"""Writes hdrive/signals/message_table.h from idl/hdrive.idl and idl/topics.table.

The IDL holds each topic type's fields (a field's trailing comment is its `[unit] description`);
topics.table holds the rest of a topic (name, QoS profile, logged, writers, rate, readers). The
header gives them to C++ as X-macros, so the signals mirror, the transport's topic table and the
logger are derived from these two files only. Run by CMake at configure time; an error names the
file and line and stops the configuration.

usage: generate_message_table.py IDL TABLE OUT
"""
import re
import sys

PROFILES = ("fast_path", "telemetry", "supervision", "command")
SCALARS = {
    "unsigned long long": "u64",
    "unsigned long": "u32",
    "double": "double",
    "boolean": "bool",
}
TEXTS = {31, 127, 255}  # hdrive/signals/text.h


class SourceError(Exception):
    pass


def fail(path, line, what):
    raise SourceError("%s:%d: %s" % (path, line, what))


def c_string(text):
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def parse_idl(path):
    """Returns (enums, structs): enum names, and struct name -> (doc, line, [fields])."""
    lines = open(path, encoding="utf-8").read().split("\n")
    enums = set()
    structs = {}
    doc = []  # the // block above the current declaration
    current = None
    field_re = re.compile(r"^\s*(?:@key\s+)?(unsigned long long|unsigned long|double|boolean|string<(\d+)>|\w+)\s+(\w+)\s*;\s*(.*)$")
    for number, raw in enumerate(lines, 1):
        line = raw.strip()
        if current is None:
            m = re.match(r"enum\s+(\w+)\s*\{", line)
            if m:
                enums.add(m.group(1))
            m = re.match(r"struct\s+(\w+)\s*\{", line)
            if m:
                name = m.group(1)
                if name in structs:
                    fail(path, number, "struct %s declared twice" % name)
                current = (name, number, [])
                structs[name] = (" ".join(doc), number, current[2])
                doc = []
            elif line.startswith("//"):
                doc.append(line[2:].strip())
            elif not line.startswith("@"):  # a blank line or another declaration ends the block
                doc = []
            continue
        if line.startswith("};"):
            if not current[2]:
                fail(path, number, "struct %s has no fields" % current[0])
            current = None
            continue
        if not line or line.startswith("//"):
            continue
        m = field_re.match(raw)
        if not m:
            fail(path, number, "cannot read this field of %s (expected `TYPE NAME;  // [unit] description`)" % current[0])
        idl_type, text_size, name, comment = m.group(1), m.group(2), m.group(3), m.group(4)
        if text_size is not None:
            if int(text_size) not in TEXTS:
                fail(path, number, "string<%s> has no signals type (known: %s)" % (text_size, ", ".join("string<%d>" % n for n in sorted(TEXTS))))
            cpp = "Text" + text_size
        elif idl_type in SCALARS:
            cpp = SCALARS[idl_type]
        elif idl_type in enums:
            cpp = idl_type
        else:
            fail(path, number, "type '%s' of %s.%s is not a scalar, string<N> or an enum declared above" % (idl_type, current[0], name))
        if not comment.startswith("//") or not comment[2:].strip():
            fail(path, number, "%s.%s needs a trailing comment `// [unit] description` (it names the log column)" % (current[0], name))
        comment = comment[2:].strip()
        unit, description = "", comment
        u = re.match(r"\[([^\]]*)\]\s*(.*)$", comment)
        if u:
            unit, description = u.group(1), u.group(2)
        if not description:
            fail(path, number, "%s.%s: the comment has a unit but no description" % (current[0], name))
        current[2].append((cpp, name, unit, description))
    if current is not None:
        fail(path, current[1], "struct %s is not closed" % current[0])
    return enums, structs


def parse_table(path, structs):
    rows = []
    seen_topics, seen_types = set(), set()
    for number, raw in enumerate(open(path, encoding="utf-8").read().split("\n"), 1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        cells = [c.strip() for c in line.split("|")]
        if len(cells) != 7:
            fail(path, number, "expected 7 columns separated by '|' (topic | type | profile | logged | writers | rate | readers), got %d" % len(cells))
        topic, type_name, profile, logged, writers, rate, readers = cells
        if not re.fullmatch(r"hdrive/[a-z_]+", topic):
            fail(path, number, "topic '%s' must be hdrive/<lower_case>" % topic)
        if topic in seen_topics:
            fail(path, number, "topic %s listed twice" % topic)
        if type_name not in structs:
            fail(path, number, "type %s is not a struct of the IDL" % type_name)
        if type_name in seen_types:
            fail(path, number, "type %s already has a topic (one type, one topic)" % type_name)
        if profile not in PROFILES:
            fail(path, number, "profile '%s' is not one of %s" % (profile, ", ".join(PROFILES)))
        if logged not in ("yes", "no"):
            fail(path, number, "logged must be yes or no, not '%s'" % logged)
        if not writers or not rate or not readers:
            fail(path, number, "writers, rate and readers must not be empty")
        seen_topics.add(topic)
        seen_types.add(type_name)
        rows.append((topic, type_name, profile, logged == "yes", writers, rate, readers))
    missing = sorted(set(structs) - seen_types)
    if missing:
        fail(path, 1, "IDL struct(s) without a topic row: %s" % ", ".join(missing))
    return rows


def macro(name, items):
    body = " \\\n".join("  " + i for i in items)
    return "#define %s \\\n%s\n" % (name, body)


def header(idl_path, table_path, structs, rows):
    out = ["// Generated by idl/generate_message_table.py from idl/hdrive.idl and idl/topics.table at",
           "// configure time. Do not edit: change those two files.",
           "#pragma once", ""]
    out.append("// F(type, name, unit, description): the fields of each type, in IDL order.")
    for topic, type_name, *_ in rows:
        fields = structs[type_name][2]
        out.append(macro("HDRIVE_FIELDS_%s(F)" % type_name,
                         ["F(%s, %s, %s, %s)" % (t, n, c_string(u), c_string(d)) for t, n, u, d in fields]))
    out.append("// X(CppName, field list macro, IDL struct name, topic name), in table order.")
    out.append(macro("HDRIVE_MESSAGES(X)",
                     ["X(%s, HDRIVE_FIELDS_%s, %s, %s)" % (ty, ty, c_string(ty), c_string(tp)) for tp, ty, *_ in rows]))
    out.append("// T(CppName, topic, profile, logged, writers, rate, readers, doc), in table order; doc is the")
    out.append("// IDL comment above the struct.")
    items = []
    for topic, ty, profile, logged, writers, rate, readers in rows:
        doc = re.sub(r"^Topic\s+%s:\s*" % re.escape(topic), "", structs[ty][0])
        items.append("T(%s, %s, %s, %s, %s, %s, %s, %s)" % (ty, c_string(topic), profile, "true" if logged else "false",
                                                             c_string(writers), c_string(rate), c_string(readers), c_string(doc)))
    out.append(macro("HDRIVE_TOPICS(T)", items))
    out.append("#define HDRIVE_TOPIC_COUNT %d" % len(rows))
    return "\n".join(out) + "\n"


def main(argv):
    if len(argv) != 4 or argv[1] in ("-h", "--help"):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    idl_path, table_path, out_path = argv[1:]
    try:
        _, structs = parse_idl(idl_path)
        rows = parse_table(table_path, structs)
    except SourceError as e:
        print("generate_message_table: %s" % e, file=sys.stderr)
        return 1
    text = header(idl_path, table_path, structs, rows)
    try:
        old = open(out_path, encoding="utf-8").read()
    except OSError:
        old = None
    if old != text:  # unchanged: keep the time stamp, nothing rebuilds
        with open(out_path, "w", encoding="utf-8") as f:
            f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
