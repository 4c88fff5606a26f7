"""ctypes structures against the C header (sizeof / offsetof), and the version handshake."""

import ctypes
import os
import shutil
import subprocess
import tempfile
import unittest

import intentnav
from intentnav import _native

HERE = os.path.dirname(os.path.abspath(__file__))
INCLUDE = os.path.normpath(os.path.join(HERE, "..", "..", "..", "capi", "include"))


def layout_lines():
    """Output of struct_layout.c: the CMake-built program ($INTENTNAV_STRUCT_LAYOUT), or
    one compiled here with cc; None when neither is available."""
    exe = os.environ.get("INTENTNAV_STRUCT_LAYOUT")
    if exe and os.path.exists(exe):
        return subprocess.run([exe], check=True, capture_output=True, text=True).stdout.splitlines()
    cc = shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
    if not cc:
        return None
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "layout")
        subprocess.run([cc, "-std=c99", "-I", INCLUDE, os.path.join(HERE, "struct_layout.c"),
                        "-o", out], check=True, capture_output=True)
        return subprocess.run([out], check=True, capture_output=True, text=True).stdout.splitlines()


class StructLayoutTest(unittest.TestCase):
    def test_sizeof_and_offsets_match_the_header(self):
        lines = layout_lines()
        if lines is None:
            self.skipTest("no C compiler and no INTENTNAV_STRUCT_LAYOUT")
        self.assertGreaterEqual(len(lines), 20)
        for line in lines:
            py, cname, size, *fields = line.split()
            st = getattr(_native, py)
            with self.subTest(struct=cname):
                self.assertEqual(ctypes.sizeof(st), int(size), cname)
                self.assertEqual([f.split("=")[0] for f in fields], [f[0] for f in st._fields_])
                for f in fields:
                    name, off = f.split("=")
                    self.assertEqual(getattr(st, name).offset, int(off), f"{cname}.{name}")

    def test_struct_size_is_checked_by_the_library(self):
        # A struct_size below the first version is STRUCT_SIZE: the library reads ours.
        base = intentnav.BaseController.simulated()
        try:
            s = _native.BaseStatus()
            s.struct_size = 4
            st = _native.lib.intentnav_base_get_status(base._h, ctypes.byref(s))
            self.assertEqual(_native.status_name(st), "STRUCT_SIZE")
            s = _native.new(_native.BaseStatus)
            self.assertEqual(_native.lib.intentnav_base_get_status(base._h, ctypes.byref(s)), 0)
            self.assertEqual(s.struct_size, ctypes.sizeof(_native.BaseStatus))
            c = _native.BaseConfig()
            _native.lib.intentnav_base_config_init(ctypes.byref(c))
            self.assertEqual(c.struct_size, ctypes.sizeof(_native.BaseConfig))
        finally:
            base.close()


class DeclarationsTest(unittest.TestCase):
    def test_every_header_function_is_declared(self):
        import re
        header = os.path.join(INCLUDE, "intentnav", "intentnav.h")
        if not os.path.exists(header):
            self.skipTest("header not found")
        with open(header) as f:
            text = f.read()
        names = set(re.findall(r"INTENTNAV_API\s+[^;(]*?\b(intentnav_\w+)\s*\(", text))
        self.assertGreater(len(names), 50)
        for name in sorted(names):
            with self.subTest(function=name):
                self.assertIn(name, _native.DECLARED)


class VersionTest(unittest.TestCase):
    def test_library_matches_package(self):
        v = intentnav.api_version()
        self.assertEqual(_native.split_version(v)[:2], _native.split_version(intentnav.API_VERSION)[:2])
        self.assertEqual(intentnav.library_version_string(), "%d.%d.%d" % _native.split_version(v))
        self.assertEqual(intentnav.__version__, "1.0.0")

    def test_check_version_refuses_other_major_and_older_minor(self):
        _native.check_version(300, 300)
        _native.check_version(399, 300)  # newer minor / patch: fine
        with self.assertRaisesRegex(ImportError, "1.3.0 is incompatible"):
            _native.check_version(10300, 300)
        with self.assertRaisesRegex(ImportError, "incompatible"):
            _native.check_version(200, 300)

    def test_create_with_other_major_is_version_mismatch(self):
        with self.assertRaises(intentnav.VersionMismatch) as cm:
            intentnav.Navigator(_api_version=intentnav.API_VERSION + 10000)
        self.assertEqual(cm.exception.status, 12)
        self.assertEqual(cm.exception.name, "VERSION_MISMATCH")
        self.assertTrue(cm.exception.message)
        with self.assertRaises(intentnav.VersionMismatch):
            intentnav.BaseController(_api_version=intentnav.API_VERSION + 10000)

    def test_library_env_path_is_used(self):
        env = os.environ.get("INTENTNAV_LIBRARY")
        if not env:
            self.skipTest("INTENTNAV_LIBRARY not set")
        self.assertEqual(os.path.realpath(intentnav.library_path()), os.path.realpath(env))


if __name__ == "__main__":
    unittest.main()
