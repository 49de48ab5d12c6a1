#!/usr/bin/env python3
"""idl/ros2_interfaces.py: the IDL -> .msg/.idl mapping (ROS 2 "About interfaces" field types),
constants, ROS 2's placeholder member, and refusal of what has no ROS 2 form.
  python3 -m unittest tools/ros2_msgs/test/ros2_interfaces_test.py   (ctest ros2_interfaces_test)
"""
import pathlib
import sys
import unittest

sys.dont_write_bytecode = True
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[3] / 'idl'))
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))
import ros2_interfaces as ri  # noqa: E402
import generate_package as gp  # noqa: E402

KINDS = '''
module demo_msgs { module msg { module dds_ {
  struct Leaf_ { octet b; };
  // A struct comment.
  struct All_ {
    boolean flag;             // trailing
    int8 a; uint16 b; long c; unsigned long long d; float e; double f;
    string s; string<8> bs;
    sequence<double> v; sequence<demo_msgs::msg::dds_::Leaf_, 4> leaves;
    double m[3]; string<4> names[2];
    std_msgs::msg::dds_::Header_ header;
    @key string id;
  };
}; }; };
module std_msgs { module msg { module dds_ { struct Header_ { string frame_id; }; }; }; };
'''


def parse(text):
    return {s.ros_name: s for s in ri.parse_idl(text, 'demo.idl')}


class Mapping(unittest.TestCase):
    def test_every_field_kind(self):
        s = parse(KINDS)['demo_msgs/msg/All']
        self.assertEqual(ri.msg_text(s), '\n'.join([
            '# A struct comment.',
            'bool flag  # trailing', 'int8 a', 'uint16 b', 'int32 c', 'uint64 d', 'float32 e',
            'float64 f', 'string s', 'string<=8 bs', 'float64[] v', 'demo_msgs/Leaf[<=4] leaves',
            'float64[3] m', 'string<=4[2] names', 'std_msgs/Header header',
            'string id  # DDS key (@key in IDL)', '']))
        self.assertEqual(ri.msg_dependencies(s), ['demo_msgs/Leaf', 'std_msgs/Header'])
        self.assertEqual(ri.idl_dependencies(s), ['demo_msgs/msg/Leaf', 'std_msgs/msg/Header'])
        idl = ri.idl_text(s)
        for line in ['#include "demo_msgs/msg/Leaf.idl"', '#include "std_msgs/msg/Header.idl"',
                     'module demo_msgs {', '  module msg {', '    struct All {',
                     '      boolean flag;', '      int32 c;', '      uint64 d;',
                     '      string<8> bs;', '      sequence<demo_msgs::msg::Leaf, 4> leaves;',
                     '      double m[3];', '      string<4> names[2];',
                     '      std_msgs::msg::Header header;', '      @key string id;']:
            self.assertIn(line + '\n', idl)
        self.assertNotIn('dds_', idl)
        self.assertEqual(ri.msg_text(parse(KINDS)['demo_msgs/msg/Leaf']), 'byte b\n')

    def test_placeholder_of_empty_structures_is_not_in_the_msg(self):
        s = parse('module p_srvs { module srv { module dds_ { struct E_Request_ { '
                  'uint8 structure_needs_at_least_one_member; }; }; }; };')['p_srvs/srv/E_Request']
        self.assertEqual(ri.msg_text(s), '')
        self.assertIn('uint8 structure_needs_at_least_one_member;', ri.idl_text(s))

    def test_escaped_names(self):
        s = parse('module std_msgs { module msg { module dds_ { struct _String_ { string data; }; }; }; };')
        self.assertIn('std_msgs/msg/String', s)
        self.assertEqual(s['std_msgs/msg/String'].wire, 'std_msgs::msg::dds_::String_')

    def test_constants(self):
        s = parse('''module p_msgs { module msg { module dds_ {
          module Mode_Constants { const uint8 OFF = 0;  // passive
                                  const int32 BACK = -2; const double G = 1.5e-3;
                                  const boolean ON = TRUE; };
          struct Mode_ { uint8 mode; };
        }; }; };''')['p_msgs/msg/Mode']
        self.assertEqual(ri.msg_text(s), 'uint8 OFF=0  # passive\nint32 BACK=-2\nfloat64 G=1.5e-3\n'
                                         'bool ON=true\nuint8 mode\n')
        idl = ri.idl_text(s)
        self.assertIn('    module Mode_Constants {\n', idl)
        self.assertIn('      const double G = 1.5e-3;\n', idl)
        self.assertIn('      const boolean ON = TRUE;\n', idl)


class Refusals(unittest.TestCase):
    def refused(self, text, why):
        with self.assertRaises(ri.IdlError) as e:
            ri.parse_idl(text, 'bad.idl')
        self.assertRegex(str(e.exception), r'^bad\.idl:\d+: ')
        self.assertIn(why, str(e.exception))

    def test_outside_the_subset(self):
        wrap = 'module p { module msg { module dds_ { %s }; }; };'
        self.refused(wrap % 'enum E_ { A, B };', '"enum" is outside the IDL subset')
        self.refused(wrap % 'typedef double D;', '"typedef" is outside the IDL subset')
        self.refused(wrap % 'struct S_ { char c; };', 'no ROS 2 .msg equivalent')
        self.refused(wrap % 'struct S_ { sequence<sequence<double>> v; };', 'nested sequences')
        self.refused(wrap % 'struct S_ { sequence<double> v[2]; };', 'arrays of sequences')
        self.refused(wrap % 'struct S { double x; };', 'wire names end with "_"')
        self.refused(wrap % 'struct S_ { other::Type t; };', 'expected a primitive or')
        self.refused('module p { module msg { struct S_ { double x; }; }; };', 'expected <pkg>::msg|srv::dds_')
        self.refused(wrap % 'module S_Constants { const string T = "x"; }; struct S_ { double x; };',
                     'only numeric and boolean constants')
        self.refused(wrap % 'module S_Constants { const uint8 T = 1; };', 'has no struct S_ beside it')
        self.refused(wrap % 'const uint8 T = 1;', 'const outside')

    def test_names_rosidl_would_reject(self):
        s = parse('module harc_msgs { module msg { module dds_ { module Bad_name_Constants { '
                  'const uint8 lower = 1; }; struct Bad_name_ { double Upper; double a__b; '
                  'double ok_one; double trailing_; }; }; }; };')['harc_msgs/msg/Bad_name']
        self.assertEqual(gp.rosidl_name_problems(s), ['type name Bad_name', 'field Upper', 'field a__b',
                                                      'field trailing_', 'constant lower'])
        with self.assertRaises(SystemExit):
            gp.package_files([s])

    def test_repository_idl_maps_without_error(self):
        idl = pathlib.Path(__file__).resolve().parents[3] / 'idl'
        structs = gp.load(idl)
        self.assertGreater(len(structs), 40)
        self.assertEqual([s.wire for s in structs if gp.rosidl_name_problems(s)
                          and s.pkg == gp.PACKAGE], [])
        files = gp.package_files(structs)
        self.assertIn('package.xml', files)
        self.assertIn('srv/SetMode.srv', files)


if __name__ == '__main__':
    unittest.main()
