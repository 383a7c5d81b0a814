"""Every proxy XML default_values equals the value the constructed VTK object has.

The defaults live in the core option structs (Filters/Core), from which the filters'
constructors take them; the proxy XMLs repeat them for the GUI. For every proxy of the
plugin (ServerManager/*.xml) this test creates a fresh instance of its VTK class in the
ClientServer interpreter (the plugin classes have no Python wrapping), calls the getter of
every property that has default_values (SetX -> GetX; AddX repeated -> GetNumberOfXs and
GetX(i)) and compares. It fails when either side changes alone, and when a property has a
default but no getter to check it by (list it in UNCHECKED with the reason). It also calls
every such setter with the XML value through the interpreter (the ClientServer wrapping sees
it).
"""

import glob
import math
import os
import re
import xml.etree.ElementTree as ET

from ligament_testing import check, setup

import ligament_modeling as lm

setup()
from paraview.modules.vtkRemotingClientServerStream import (  # noqa: E402
    vtkClientServerInterpreterInitializer, vtkClientServerStream)

INTERP = vtkClientServerInterpreterInitializer.GetGlobalInterpreter()

# (proxy, property) with a default that no getter reads back, and why.
UNCHECKED = {}


def run(text):
    """Processes a stream given in its text form; returns (ok, reply text)."""
    stream = vtkClientServerStream()
    check(stream.StreamFromString(text) == 1, "not a stream: %r" % text)
    ok = INTERP.ProcessStream(stream)
    return ok, INTERP.GetLastResult().StreamToString().strip()


def values(reply):
    """The values of 'Reply float64(0.5)', 'Reply int32a(1, 2)', 'Reply text' or 'Reply string0'."""
    body = reply[len("Reply "):] if reply.startswith("Reply ") else reply
    if body == "string0" or body == "":
        return [""]
    m = re.match(r"^([a-z]+[0-9]*a?)\((.*)\)$", body, re.S)
    if m and m.group(1) in ("string", ):
        return [m.group(2)]
    if m and m.group(1) == "bool":
        return [1.0 if m.group(2) == "true" else 0.0]
    if m:
        return [float(v) for v in m.group(2).split(",")]
    if body in ("true", "false"):
        return [1.0 if body == "true" else 0.0]
    return [body]


TYPES = {"IntVectorProperty": "int32", "DoubleVectorProperty": "float64",
         "IdTypeVectorProperty": "int64"}


def arguments(xml_values, kind):
    """The stream text of the XML values as setter arguments."""
    if kind == "StringVectorProperty":
        return " ".join("string(%s)" % v for v in xml_values)
    return " ".join("%s(%s)" % (TYPES[kind], v) for v in xml_values)


def same(xml_values, got, kind):
    if kind == "StringVectorProperty":
        return [str(v) for v in got] == xml_values
    if len(xml_values) != len(got):
        return False
    for a, b in zip(xml_values, got):
        if not isinstance(b, float):
            return False
        a = float(a)
        # The stream's text form prints 6 significant digits (3.92857 for 11 / 2.8).
        if not (a == b or abs(a - b) <= 5e-6 * max(1e-300, abs(a))):
            return False
    return True


checked = 0
setters = 0
problems = []
proxies = 0
xmls = sorted(glob.glob(os.path.join(lm.project_root(), "ServerManager", "*.xml")))
check(len(xmls) >= 18, "found the proxy XMLs: %d" % len(xmls))
for path in xmls:
    root = ET.parse(path).getroot()
    for proxy in root.iter():
        if not proxy.tag.endswith("Proxy") or not proxy.get("class", "").startswith("vtk"):
            continue
        cls = proxy.get("class")
        if not cls.startswith("vtk") or cls == "vtkParallelSerialWriter":
            continue
        proxies += 1
        oid = int(str(INTERP.GetNextAvailableId()))
        ok, reply = run("New %s id_value(%d)\n" % (cls, oid))
        check(ok, "%s: cannot create %s: %s" % (path, cls, reply))
        for prop in proxy:
            default = prop.get("default_values")
            command = prop.get("command", "")
            if default is None or prop.get("information_only") == "1" or not command:
                continue
            key = (proxy.get("name"), prop.get("name"))
            if key in UNCHECKED:
                continue
            xml_values = default.split() if prop.tag != "StringVectorProperty" else [default]
            if command.startswith("Set"):
                ok, reply = run("Invoke id_value(%d) Get%s\n" % (oid, command[3:]))
                got = values(reply) if ok else None
            elif command.startswith("Add") and prop.get("repeat_command") == "1":
                ok, reply = run("Invoke id_value(%d) GetNumberOf%s\n" % (oid, prop.get("name")))
                got = None
                if ok:
                    n = int(values(reply)[0])
                    got = []
                    for i in range(n):
                        ok, reply = run("Invoke id_value(%d) Get%s int32(%d)\n" % (oid, command[3:], i))
                        got += values(reply) if ok else [None]
            else:
                ok, got = False, None
            if not ok or got is None:
                problems.append("%s %s.%s: no getter for %s (reply %r); add one or list it in "
                                "UNCHECKED" % (os.path.basename(path), *key, command, reply))
                continue
            checked += 1
            if not same(xml_values, got, prop.tag):
                problems.append("%s %s.%s: XML default_values %s but %s constructs with %s"
                                % (os.path.basename(path), key[0], key[1], xml_values, cls, got))
            # The setter the XML calls, with its own default (repeated: cleaned, then one call
            # per value).
            if prop.get("repeat_command") == "1":
                if prop.get("clean_command"):
                    run("Invoke id_value(%d) %s\n" % (oid, prop.get("clean_command")))
                calls = [[v] for v in xml_values]
            else:
                calls = [xml_values]
            for args in calls:
                ok, reply = run("Invoke id_value(%d) %s %s\n"
                                % (oid, command, arguments(args, prop.tag)))
                if not ok:
                    problems.append("%s %s.%s: %s(%s) not callable through the ClientServer "
                                    "wrapping: %s" % (os.path.basename(path), key[0], key[1],
                                                      command, args, reply))
                setters += 1
        run("Delete id_value(%d)\n" % oid)

print("%d proxies, %d defaults compared, %d setter calls" % (proxies, checked, setters))
check(proxies >= 19, "every proxy of the plugin: %d" % proxies)
check(checked >= 100, "most properties compared: %d" % checked)
check(not problems, "defaults disagree:\n  " + "\n  ".join(problems))
print("proxy defaults: OK")
