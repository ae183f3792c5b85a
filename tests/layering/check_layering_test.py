"""check_layering.py on small synthetic graphs: each rule broken once, directly and through an
intermediate target, must be reported with the offending path; a graph that keeps the rules
must pass."""
import contextlib
import io
import os
import tempfile
import unittest

import check_layering

# A graph that keeps every rule: the three layers over format, Embree and OpenSubdiv only in
# the pipeline, runtime on OpenGL.
CLEAN = """\
trillium_format_basis|format||
trillium_format_container|format|trillium_format_basis;trillium_format_draco|trillium_format_basis;$<LINK_ONLY:trillium_format_draco>
trillium_format_draco|format||
trillium_runtime_gl|runtime|trillium_format_container;OpenGL::GL|trillium_format_container;OpenGL::GL
trillium_pipeline_raytrace|pipeline|embree;trillium_format_basis|embree;trillium_format_basis
trillium_pipeline_subdivide|pipeline|OpenSubdiv::osdCPU|$<LINK_ONLY:OpenSubdiv::osdCPU>
trillium_player|samples|trillium_runtime_gl;trillium_pipeline_raytrace|
embree|imported||TBB::tbb
OpenSubdiv::osdCPU|imported||
OpenGL::GL|imported||
TBB::tbb|imported||
"""


def check(text):
    return check_layering.violations(check_layering.parse_graph(text))


class LayeringRules(unittest.TestCase):
    def assert_reported(self, graph, *path):
        found = check(graph)
        self.assertTrue(any(" -> ".join(path) in line for line in found),
                        f"no violation naming {' -> '.join(path)} in {found}")

    def test_clean_graph_passes(self):
        self.assertEqual(check(CLEAN), [])

    def test_format_linking_pipeline(self):
        graph = CLEAN + "trillium_format_image|format|trillium_pipeline_raytrace|\n"
        self.assert_reported(graph, "trillium_format_image", "trillium_pipeline_raytrace")

    def test_format_linking_runtime_through_another_format_library(self):
        graph = CLEAN.replace("trillium_format_draco|format||",
                              "trillium_format_draco|format||trillium_runtime_gl")
        self.assert_reported(graph, "trillium_format_container", "trillium_format_draco",
                             "trillium_runtime_gl")

    def test_runtime_linking_pipeline(self):
        graph = CLEAN + "trillium_runtime_cpu|runtime|trillium_pipeline_subdivide|\n"
        self.assert_reported(graph, "trillium_runtime_cpu", "trillium_pipeline_subdivide")

    def test_runtime_linking_embree_transitively(self):
        # Through an imported target's interface, not named by any Trillium target.
        graph = CLEAN.replace("OpenGL::GL|imported||", "OpenGL::GL|imported||embree")
        self.assert_reported(graph, "trillium_runtime_gl", "OpenGL::GL", "embree")

    def test_runtime_linking_opensubdiv_directly(self):
        graph = CLEAN + "trillium_runtime_scene|runtime|OpenSubdiv::osdCPU|\n"
        self.assert_reported(graph, "trillium_runtime_scene", "OpenSubdiv::osdCPU")

    def test_runtime_linking_an_embree_library_file(self):
        graph = CLEAN + "trillium_runtime_scene|runtime|/usr/lib/libembree3.so|\n"
        self.assert_reported(graph, "trillium_runtime_scene", "/usr/lib/libembree3.so")

    def test_pipeline_linking_runtime_through_an_interface_library(self):
        graph = CLEAN + ("trillium_pipeline_all|pipeline||trillium_pipeline_raytrace;"
                         "trillium_runtime_gl\n"
                         "trillium_pipeline_sweep|pipeline|trillium_pipeline_all|\n")
        self.assert_reported(graph, "trillium_pipeline_sweep", "trillium_pipeline_all",
                             "trillium_runtime_gl")

    def test_samples_and_tests_may_link_anything(self):
        graph = CLEAN + "trillium_test_all|tests|trillium_runtime_gl;trillium_pipeline_raytrace|\n"
        self.assertEqual(check(graph), [])

    def test_main_fails_and_names_the_edge(self):
        graph = CLEAN + "trillium_format_image|format|trillium_pipeline_raytrace|\n"
        with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
            f.write(graph)
        try:
            out = io.StringIO()
            with contextlib.redirect_stdout(out):
                status = check_layering.main(["check_layering.py", f.name])
        finally:
            os.unlink(f.name)
        self.assertEqual(status, 1)
        self.assertIn("trillium_format_image -> trillium_pipeline_raytrace", out.getvalue())

    def test_malformed_graph_is_an_error(self):
        with self.assertRaises(ValueError):
            check_layering.parse_graph("trillium_format_basis|format\n")


if __name__ == "__main__":
    unittest.main()
