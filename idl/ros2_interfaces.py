#!/usr/bin/env python3
"""harc's IDL as ROS 2 interfaces: the one generator of the .msg/.srv text and of rosidl's .idl
form, used by gen_msg_headers.py (the type registry's schemas, hence MCAP bags and
rt/_harc/type_information) and by tools/ros2_msgs (the harc_msgs package for ROS 2 workspaces).

Input: the IDL subset idl/*.idl uses, laid out as ROS 2 lays out its wire types —
`module <pkg> { module msg|srv { module dds_ { struct <Name>_ { <type> <field>; ... }; }; }; };`.
Constants are written as ROS 2's DDS IDL writes them, in a module beside the struct:
`module dds_ { module <Name>_Constants { const uint8 MODE_OFF = 0; }; struct <Name>_ {...}; };`.
Anything outside that subset (enum, union, typedef, string constants, ...) is refused with the
file and line, never guessed.

Mapping (ROS 2 "About interfaces", field types table; design article "IDL interface definition"):
  boolean->bool, octet->byte, int8..uint64 (and short/long/long long/unsigned ...) -> intN/uintN,
  float->float32, double->float64, string->string, string<N>->string<=N,
  sequence<T>->T[], sequence<T, N>->T[<=N], T name[N]->T[N],
  <pkg>::msg::dds_::<Name>_ -> pkg/Name in .msg, pkg::msg::Name in .idl (#include "pkg/msg/Name.idl"),
  const T NAME = v in <Name>_Constants -> `T NAME=v` first in the .msg, module Name_Constants in .idl.
The placeholder member ROS 2 adds to empty structures (`uint8 structure_needs_at_least_one_member`)
is not written to .msg (an empty .msg is what produces it); `@key` has no .msg form (kept in .idl).
"""
import os
import re
import sys

PRIMITIVES = {
    'boolean': 'bool', 'octet': 'byte', 'char': None, 'int8': 'int8', 'uint8': 'uint8',
    'int16': 'int16', 'uint16': 'uint16', 'int32': 'int32', 'uint32': 'uint32',
    'int64': 'int64', 'uint64': 'uint64', 'short': 'int16', 'unsigned short': 'uint16',
    'long': 'int32', 'unsigned long': 'uint32', 'long long': 'int64',
    'unsigned long long': 'uint64', 'float': 'float32', 'double': 'float64',
    'string': 'string', 'wstring': 'wstring',
}
# The .msg primitive -> the IDL spelling rosidl writes.
IDL_SPELLING = {'bool': 'boolean', 'byte': 'octet', 'float32': 'float', 'float64': 'double'}
PLACEHOLDER = 'structure_needs_at_least_one_member'
SEPARATOR = '=' * 80

TOKEN = re.compile(r'\s+|(//[^\n]*)|(/\*.*?\*/)|(@\w+)|(::)|(\w+)|(.)', re.S)


class IdlError(Exception):
    pass


class Type:
    """A field's type: primitive (msg spelling), string bound, or a struct's wire path."""

    def __init__(self, primitive=None, struct=None, string_bound=None):
        self.primitive, self.struct, self.string_bound = primitive, struct, string_bound


class Field:
    def __init__(self, name, type_, seq=False, seq_bound=None, array=None, key=False, comment=''):
        self.name, self.type, self.seq, self.seq_bound, self.array = name, type_, seq, seq_bound, array
        self.key, self.comment = key, comment


class Constant:
    def __init__(self, type_, name, value, comment):
        self.type, self.name, self.value, self.comment = type_, name, value, comment


class Struct:
    def __init__(self, pkg, kind, wire_name, comment, idl_file):
        self.pkg, self.kind, self.wire_name, self.comment, self.idl_file = pkg, kind, wire_name, comment, idl_file
        self.fields = []
        self.constants = []

    @property
    def name(self):  # ROS 2 name, e.g. WheelState (wire WheelState_, IDL escape _String_ -> String)
        n = self.wire_name[1:] if self.wire_name.startswith('_') else self.wire_name
        return n[:-1]

    @property
    def wire(self):  # harc_msgs::msg::dds_::WheelState_
        return f'{self.pkg}::{self.kind}::dds_::{self.wire_name[1:] if self.wire_name.startswith("_") else self.wire_name}'

    @property
    def ros_name(self):  # harc_msgs/msg/WheelState
        return f'{self.pkg}/{self.kind}/{self.name}'

    @property
    def msg_ref(self):  # how a .msg field names it: harc_msgs/WheelState
        return f'{self.pkg}/{self.name}'

    def data_fields(self):
        """The fields a .msg lists: without ROS 2's placeholder of empty structures."""
        if len(self.fields) == 1 and self.fields[0].name == PLACEHOLDER:
            return []
        return self.fields


def tokenize(text, path):
    """[(kind, value, line)] without whitespace; comments kept by line for the .msg text."""
    tokens, comments, line = [], {}, 1
    text = re.sub(r'^[ \t]*#[^\n]*', '', text, flags=re.M)  # preprocessor lines
    for m in TOKEN.finditer(text):
        s = m.group(0)
        if m.group(1):  # (text, whole line?): only whole-line comments lead a struct
            whole = not tokens or tokens[-1][2] != line
            comments.setdefault(line, (m.group(1)[2:].strip(), whole))
        elif m.group(3):
            tokens.append(('@', m.group(3)[1:], line))
        elif m.group(4):
            tokens.append(('::', s, line))
        elif m.group(5):
            tokens.append(('w', s, line))
        elif m.group(6):
            tokens.append(('p', s, line))
        line += s.count('\n')
    return tokens, comments


class Parser:
    def __init__(self, text, path):
        self.path = path
        self.toks, self.comments = tokenize(text, path)
        self.i = 0

    def fail(self, what):
        line = self.toks[min(self.i, len(self.toks) - 1)][2] if self.toks else 0
        raise IdlError(f'{self.path}:{line}: {what}')

    def peek(self, k=0):
        return self.toks[self.i + k][1] if self.i + k < len(self.toks) else None

    def take(self, want=None):
        if self.i >= len(self.toks):
            self.fail(f'unexpected end of file (expected {want})')
        t = self.toks[self.i]
        if want is not None and t[1] != want:
            self.fail(f'expected "{want}", found "{t[1]}"')
        self.i += 1
        return t

    def leading_comment(self, line):
        out = []
        while self.comments.get(line - 1, ('', False))[1]:
            line -= 1
            out.insert(0, self.comments[line][0])
        return out

    def parse(self):
        structs, self.constants_of = [], {}
        self.block([], structs)
        for (path, base), (constants, line) in self.constants_of.items():
            owner = [s for s in structs if [s.pkg, s.kind, 'dds_'] == list(path) and s.wire_name == base + '_']
            if not owner:
                raise IdlError(f'{self.path}:{line}: module {base}_Constants has no struct {base}_ beside it')
            owner[0].constants = constants
        return structs

    def constant(self, modules):
        if len(modules) != 4 or modules[1] not in ('msg', 'srv') or modules[2] != 'dds_' \
                or not modules[3].endswith('_Constants'):
            self.fail('const outside <pkg>::msg|srv::dds_::<Name>_Constants')
        line = self.take('const')[2]
        t = self.type_()
        if isinstance(t, tuple) or t.struct or t.primitive in ('string', 'wstring'):
            self.fail('only numeric and boolean constants map to ROS 2 here')
        name = self.take()[1]
        self.take('=')
        value = ''
        while self.peek() != ';':
            value += self.take()[1]
        self.take(';')
        if t.primitive == 'bool':
            if value not in ('TRUE', 'FALSE'):
                self.fail(f'boolean constant {name} = {value}: expected TRUE or FALSE')
        elif not re.fullmatch(r'[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?|[-+]?0[xX][0-9a-fA-F]+', value):
            self.fail(f'constant {name} = {value}: expected a number')
        key = (tuple(modules[:3]), modules[3][:-len('_Constants')])
        self.constants_of.setdefault(key, ([], line))[0].append(
            Constant(t, name, value, self.comments.get(line, ('',))[0]))

    def block(self, modules, structs):
        while self.peek() is not None and self.peek() != '}':
            word = self.peek()
            if word == 'module':
                self.take()
                name = self.take()[1]
                self.take('{')
                self.block(modules + [name], structs)
                self.take('}')
                self.take(';')
            elif word == 'const':
                self.constant(modules)
            elif word == 'struct':
                if len(modules) != 3 or modules[1] not in ('msg', 'srv') or modules[2] != 'dds_':
                    self.fail(f'struct in {"::".join(modules) or "global scope"}: expected <pkg>::msg|srv::dds_')
                line = self.take()[2]
                name = self.take()[1]
                if not name.endswith('_'):
                    self.fail(f'struct {name}: wire names end with "_"')
                comment = self.leading_comment(line)
                if line in self.comments and not self.comments[line][1]:
                    comment.append(self.comments[line][0])  # a one-line struct's trailing comment
                s = Struct(modules[0], modules[1], name, comment, os.path.basename(self.path))
                self.take('{')
                while self.peek() != '}':
                    s.fields += self.fields_of(line)
                self.take('}')
                self.take(';')
                structs.append(s)
            else:
                self.fail(f'"{word}" is outside the IDL subset harc maps to ROS 2 (module, struct, const)')

    def type_(self):
        words = [self.take()[1]]
        while words[-1] in ('unsigned', 'long') and self.peek() in ('long', 'short'):
            words.append(self.take()[1])
        name = ' '.join(words)
        if name == 'sequence':
            self.take('<')
            inner = self.type_()
            bound = None
            if self.peek() == ',':
                self.take()
                bound = int(self.take()[1])
            self.take('>')
            return ('seq', inner, bound)
        if name in ('string', 'wstring') and self.peek() == '<':
            self.take('<')
            bound = int(self.take()[1])
            self.take('>')
            return Type(primitive=name, string_bound=bound)
        if name in PRIMITIVES:
            if PRIMITIVES[name] is None:
                self.fail(f'IDL type "{name}" has no ROS 2 .msg equivalent')
            return Type(primitive=PRIMITIVES[name])
        while self.peek() == '::':
            self.take()
            name += '::' + self.take()[1]
        parts = name.split('::')
        if len(parts) != 4 or parts[2] != 'dds_':
            self.fail(f'type "{name}": expected a primitive or <pkg>::msg::dds_::<Name>_')
        return Type(struct=name)

    def fields_of(self, struct_line):
        key = False
        while self.toks[self.i][0] == '@':
            key = key or self.take()[1] == 'key'
        t = self.type_()
        out = []
        while True:
            name_tok = self.take()
            array = None
            if self.peek() == '[':
                self.take('[')
                array = int(self.take()[1])
                self.take(']')
            seq, bound, base = False, None, t
            if isinstance(t, tuple):
                seq, base, bound = True, t[1], t[2]
                if isinstance(base, tuple):
                    self.fail('nested sequences have no ROS 2 .msg form')
            if seq and array is not None:
                self.fail('arrays of sequences have no ROS 2 .msg form')
            comment = '' if name_tok[2] == struct_line else self.comments.get(name_tok[2], ('',))[0]
            out.append(Field(name_tok[1], base, seq, bound, array, key, comment))
            if self.peek() == ',':
                self.take()
                continue
            self.take(';')
            return out


def parse_idl(text, path):
    """All structs of one IDL file, in file order. @throws IdlError."""
    return Parser(text, path).parse()


def wire_to_ros(wire):
    """harc_msgs::msg::dds_::Joint_ -> ('harc_msgs', 'msg', 'Joint')."""
    pkg, kind, _, name = wire.split('::')
    name = name[1:] if name.startswith('_') else name
    return pkg, kind, name[:-1]


def msg_type(f):
    """The .msg spelling of a field's type, e.g. float64[<=3], string<=8, std_msgs/Header[]."""
    t = f.type
    if t.struct:
        pkg, _, name = wire_to_ros(t.struct)
        base = f'{pkg}/{name}'
    else:
        base = t.primitive + (f'<={t.string_bound}' if t.string_bound else '')
    if f.seq:
        return base + (f'[<={f.seq_bound}]' if f.seq_bound else '[]')
    if f.array is not None:
        return base + f'[{f.array}]'
    return base


def msg_text(s):
    """The .msg text of one struct (what msg/<Name>.msg holds), ending with a newline."""
    lines = [f'# {c}'.rstrip() for c in s.comment]
    for c in s.constants:
        value = {'TRUE': 'true', 'FALSE': 'false'}.get(c.value, c.value)
        lines.append(f'{c.type.primitive} {c.name}={value}' + (f'  # {c.comment}' if c.comment else ''))
    for f in s.data_fields():
        line = f'{msg_type(f)} {f.name}'
        notes = [f.comment] if f.comment else []
        if f.key:
            notes.append('DDS key (@key in IDL)')
        if notes:
            line += '  # ' + '; '.join(notes)
        lines.append(line)
    return '\n'.join(lines) + '\n' if lines else ''


def msg_dependencies(s):
    """The types a struct's .msg names, as it names them (pkg/Name): rosbag2's MSG: headers."""
    return sorted({f'{wire_to_ros(f.type.struct)[0]}/{wire_to_ros(f.type.struct)[2]}'
                   for f in s.data_fields() if f.type.struct})


def idl_dependencies(s):
    """The types a struct's rosidl .idl includes (pkg/msg/Name): rosbag2's IDL: headers."""
    return sorted({'/'.join(wire_to_ros(f.type.struct)) for f in s.fields if f.type.struct})


def idl_type(f):
    t = f.type
    if t.struct:
        base = '::'.join(wire_to_ros(t.struct))
    else:
        base = IDL_SPELLING.get(t.primitive, t.primitive)
        if t.string_bound:
            base += f'<{t.string_bound}>'
    if f.seq:
        return f'sequence<{base}, {f.seq_bound}>' if f.seq_bound else f'sequence<{base}>'
    return base


def idl_text(s):
    """One struct in the form rosidl_adapter generates for a .msg (pkg/msg/Name.idl)."""
    out = [f'// generated by harc idl/ros2_interfaces.py from {s.idl_file}', '']
    deps = idl_dependencies(s)
    out += [f'#include "{d}.idl"' for d in deps]
    if deps:
        out.append('')
    out += [f'module {s.pkg} {{', f'  module {s.kind} {{']
    if s.constants:
        out.append(f'    module {s.name}_Constants {{')
        for c in s.constants:
            if c.comment:
                out.append(f'      // {c.comment}')
            out.append(f'      const {IDL_SPELLING.get(c.type.primitive, c.type.primitive)} {c.name} = {c.value};')
        out.append('    };')
    out += [f'    // {c}'.rstrip() for c in s.comment]
    out.append(f'    struct {s.name} {{')
    for f in s.fields:
        if f.comment:
            out.append(f'      // {f.comment}')
        key = '@key ' if f.key else ''
        dims = f'[{f.array}]' if f.array is not None else ''
        out.append(f'      {key}{idl_type(f)} {f.name}{dims};')
    out += ['    };', '  };', '};', '']
    return '\n'.join(out)


def main():
    """Prints the .msg (or with --idl the .idl) text of every struct of the files given."""
    as_idl = '--idl' in sys.argv
    for path in [a for a in sys.argv[1:] if not a.startswith('--')]:
        with open(path) as f:
            for s in parse_idl(f.read(), path):
                print(f'--- {s.ros_name}\n' + (idl_text(s) if as_idl else msg_text(s)), end='')


if __name__ == '__main__':
    main()
