#!/usr/bin/env python3
"""Generates from idl/ the ROS 2 message package harc_msgs for colcon workspaces
(docs/ros2_interop.md), with the .msg text of idl/ros2_interfaces.py — the generator whose
text the type registry, MCAP bags and rt/_harc/type_information carry:

  OUT/harc_msgs/msg/<Name>.msg   every struct of module harc_msgs::msg
  OUT/harc_msgs/srv/<Name>.srv   every <Name>_Request_/<Name>_Response_ pair of harc_msgs::srv
  OUT/harc_msgs/package.xml, CMakeLists.txt   rosidl_generate_interfaces with the packages
                                 the messages use (std_msgs, geometry_msgs, ...)

With --samples-cpp FILE it also writes the C++ of tools/ros2_msgs/test's CDR sample helper:
one deterministic value of EVERY type of idl/ (harc_msgs and the ROS 2 types harc mirrors),
filled into fastddsgen's class, and the same value as JSON, for the byte-for-byte comparison
with @foxglove/rosmsg2-serialization.

  generate_package.py --idl-dir idl --out DIR [--samples-cpp FILE]
"""
import argparse
import json
import pathlib
import re
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / 'idl'))
import ros2_interfaces as ri  # noqa: E402

PACKAGE = 'harc_msgs'
VERSION = '0.1.0'


def load(idl_dir):
    structs = []
    for path in sorted(pathlib.Path(idl_dir).glob('*.idl')):
        structs += ri.parse_idl(path.read_text(), str(path))
    return structs


def write_if_changed(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text() != text:
        path.write_text(text)


# rosidl_adapter's naming rules (parser.py): what `rosidl_generate_interfaces` would reject.
TYPE_NAME = re.compile(r'[A-Z][A-Za-z0-9]*')
FIELD_NAME = re.compile(r'(?!.*__)(?!.*_$)[a-z][a-z0-9_]*')
CONSTANT_NAME = re.compile(r'(?!.*__)(?!.*_$)[A-Z][A-Z0-9_]*')


def rosidl_name_problems(s):
    """Why rosidl would refuse the package's interface for struct `s` ([] when it would not)."""
    base = s.name
    for suffix in ('_Request', '_Response'):
        if s.kind == 'srv' and base.endswith(suffix):
            base = base[:-len(suffix)]
    out = [] if TYPE_NAME.fullmatch(base) else [f'type name {base}']
    out += [f'field {f.name}' for f in s.data_fields() if not FIELD_NAME.fullmatch(f.name)]
    out += [f'constant {c.name}' for c in s.constants if not CONSTANT_NAME.fullmatch(c.name)]
    return out


def package_files(structs):
    """{relative path: text} of the harc_msgs package."""
    own = [s for s in structs if s.pkg == PACKAGE]
    for s in own:
        if rosidl_name_problems(s):
            sys.exit(f'{s.idl_file}: {s.wire}: not a valid ROS 2 name for rosidl: '
                     f'{", ".join(rosidl_name_problems(s))}')
    by_wire = {s.wire: s for s in structs}
    files, interfaces, deps = {}, [], set()
    for s in own:
        for f in s.fields:
            if f.type.struct and ri.wire_to_ros(f.type.struct)[0] != PACKAGE:
                deps.add(ri.wire_to_ros(f.type.struct)[0])
    for s in own:
        if s.kind == 'msg':
            files[f'msg/{s.name}.msg'] = ri.msg_text(s)
            interfaces.append(f'msg/{s.name}.msg')
        elif s.name.endswith('_Request'):
            srv = s.name[:-len('_Request')]
            response = by_wire.get(f'{PACKAGE}::srv::dds_::{srv}_Response_')
            if response is None:
                sys.exit(f'{s.idl_file}: {s.wire} has no {srv}_Response_')
            files[f'srv/{srv}.srv'] = ri.msg_text(s) + '---\n' + ri.msg_text(response)
            interfaces.append(f'srv/{srv}.srv')
        elif not (s.name.endswith('_Response') and
                  f'{PACKAGE}::srv::dds_::{s.name[:-len("_Response")]}_Request_' in by_wire):
            sys.exit(f'{s.idl_file}: {s.wire}: harc_msgs::srv holds only <Name>_Request_/_Response_ pairs')
    deps = sorted(deps)
    files['package.xml'] = '\n'.join([
        '<?xml version="1.0"?>',
        '<?xml-model href="http://download.ros.org/schema/package_format3.xsd" '
        'schematypens="http://www.w3.org/2001/XMLSchema"?>',
        '<package format="3">',
        f'  <name>{PACKAGE}</name>',
        f'  <version>{VERSION}</version>',
        '  <description>harc\'s messages and services (generated from harc\'s idl/ by '
        'tools/ros2_msgs/generate_package.py; do not edit)</description>',
        '  <maintainer email="harc@example.org">harc</maintainer>',
        '  <license>Apache-2.0</license>',
        '  <buildtool_depend>ament_cmake</buildtool_depend>',
        '  <buildtool_depend>rosidl_default_generators</buildtool_depend>',
        *[f'  <depend>{d}</depend>' for d in deps],
        '  <exec_depend>rosidl_default_runtime</exec_depend>',
        '  <member_of_group>rosidl_interface_packages</member_of_group>',
        '  <export>',
        '    <build_type>ament_cmake</build_type>',
        '  </export>',
        '</package>', ''])
    files['CMakeLists.txt'] = '\n'.join([
        '# Generated from harc\'s idl/ by tools/ros2_msgs/generate_package.py; do not edit.',
        'cmake_minimum_required(VERSION 3.8)',
        f'project({PACKAGE})',
        '',
        'find_package(ament_cmake REQUIRED)',
        'find_package(rosidl_default_generators REQUIRED)',
        *[f'find_package({d} REQUIRED)' for d in deps],
        '',
        'rosidl_generate_interfaces(${PROJECT_NAME}',
        *[f'  "{i}"' for i in sorted(interfaces)],
        f'  DEPENDENCIES {" ".join(deps)}',
        ')',
        '',
        'ament_export_dependencies(rosidl_default_runtime)',
        'ament_package()', ''])
    return files


# ------------------------------------------------------------------ samples
class Sampler:
    """Deterministic values: a running counter picks every primitive, string and length, so
    that fields differ, sequences have 0..3 elements (alignment after empty ones is covered)
    and every value is exact in C++, JSON and JavaScript."""

    INT_RANGES = {'int8': (-128, 127), 'uint8': (0, 255), 'int16': (-32768, 32767),
                  'uint16': (0, 65535), 'int32': (-2**31, 2**31 - 1), 'uint32': (0, 2**32 - 1),
                  'int64': (-2**63, 2**63 - 1), 'uint64': (0, 2**64 - 1), 'byte': (0, 255)}

    def __init__(self, by_wire):
        self.by_wire, self.k = by_wire, 0

    def next(self):
        self.k += 1
        return self.k

    def primitive(self, p, bound=None):
        k = self.next()
        if p == 'bool':
            return k % 2 == 1, 'true' if k % 2 == 1 else 'false'
        if p == 'float32':
            v = (k % 200) * 0.5 - 37.25  # exact in binary32
            return v, repr(v) + 'f'
        if p == 'float64':
            v = k * 1.000123 - 1e3 / k
            return v, repr(v)
        if p in ('string', 'wstring'):
            # ASCII: @foxglove/cdr 3.x's CdrWriter.string sizes strings in UTF-16 code units and
            # cuts non-ASCII ones short (docs/ros2_interop.md), so they cannot be compared.
            v = f's{k}' + 'x' * (k % 5)
            if bound:
                v = v[:bound]
            return v, json.dumps(v, ensure_ascii=False)
        lo, hi = self.INT_RANGES[p]
        # Near the top of the range for wide types (sign and high bytes exercised).
        v = hi - 3 * k if p in ('int64', 'uint64', 'uint32') else lo + (k * 37) % (hi - lo)
        if p == 'int64' and k % 2:
            v = lo + 5 * k
        lit = {'int64': f'INT64_C({v})' if v != lo else 'INT64_MIN',
               'uint64': f'UINT64_C({v})', 'uint32': f'{v}u'}.get(p, str(v))
        return (str(v) if p in ('int64', 'uint64') else v), lit

    def struct(self, s, expr, stmts):
        value = {}
        for f in s.data_fields():
            value[f.name] = self.field(f, f'{expr}.{f.name}()', stmts)
        for f in s.fields:
            if f not in s.data_fields():  # ROS 2's placeholder: zero, as MessageWriter writes
                stmts.append(f'{expr}.{f.name}() = 0;')
        return value

    def element(self, f, expr, stmts):
        if f.type.struct:
            return self.struct(self.by_wire[f.type.struct], expr, stmts)
        v, lit = self.primitive(f.type.primitive, f.type.string_bound)
        stmts.append(f'{expr} = {lit};')
        return v

    def field(self, f, expr, stmts):
        if f.seq or f.array is not None:
            n = f.array if f.array is not None else min(self.next() % 4, f.seq_bound or 3)
            if f.seq:
                stmts.append(f'{expr}.resize({n});')
            return [self.element(f, f'{expr}[{i}]', stmts) for i in range(n)]
        return self.element(f, expr, stmts)


def samples_cpp(structs):
    by_wire = {s.wire: s for s in structs}
    sampler = Sampler(by_wire)
    stems = sorted({s.idl_file[:-4] for s in structs})
    out = ['// Generated by tools/ros2_msgs/generate_package.py --samples-cpp. Do not edit.',
           '// One deterministic value of every idl/ type (tools/ros2_msgs/test).',
           '#include <cstdint>', '#include "cdr_sample_emit.hpp"',
           *[f'#include <harc/msg/{stem}.hpp>' for stem in stems], '',
           'namespace harc::ros2_msgs {', 'void emit_all_samples() {']
    for s in structs:
        stmts = []
        value = sampler.struct(s, 'm', stmts)
        out.append('  {')
        out.append(f'    {s.wire} m;')
        out += [f'    {x}' for x in stmts]
        out.append(f'    emit_sample(m, "{s.wire}", R"harcjson({json.dumps(value, ensure_ascii=False)})harcjson");')
        out.append('  }')
    out += ['}', '}  // namespace harc::ros2_msgs', '']
    return '\n'.join(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--idl-dir', required=True)
    ap.add_argument('--out', required=True, help='the package lands in OUT/harc_msgs')
    ap.add_argument('--samples-cpp')
    a = ap.parse_args()
    try:
        structs = load(a.idl_dir)
    except ri.IdlError as e:
        sys.exit(str(e))
    root = pathlib.Path(a.out) / PACKAGE
    for rel, text in package_files(structs).items():
        write_if_changed(root / rel, text)
    if a.samples_cpp:
        write_if_changed(pathlib.Path(a.samples_cpp), samples_cpp(structs))


if __name__ == '__main__':
    main()
