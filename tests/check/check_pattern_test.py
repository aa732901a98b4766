#!/usr/bin/env python3
"""The independent checker must catch what it claims to: one flatten job of the cow (whose pattern has
outline crossings, overlaps and unequal seam sides, so that no recomputed figure is a trivial 0), then
each test damages one figure or one file by a little and expects the checker to name it.

usage: check_pattern_test.py FLATCUT MESH
"""
import json
from collections import defaultdict
import re
import shutil
import sys
import tempfile
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import check_pattern  # noqa: E402

FLATCUT, MESH = sys.argv[1], Path(sys.argv[2])


class CheckerCatchesDamage(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.job = Path(tempfile.mkdtemp())
        check_pattern.run_job(FLATCUT, MESH, ["--nest-width", "60"], cls.job)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.job)

    def setUp(self):
        self.folder = Path(tempfile.mkdtemp())
        for file in self.job.iterdir():
            shutil.copy(file, self.folder)
        self.result = json.loads((self.folder / "result.json").read_text())

    def tearDown(self):
        shutil.rmtree(self.folder)

    def mismatches_after(self, change_result=None, file=None, change_text=None):
        if change_result:
            change_result(self.result)
            (self.folder / "result.json").write_text(json.dumps(self.result))
        if file:
            path = self.folder / file
            changed = change_text(path.read_text())
            self.assertNotEqual(changed, path.read_text(), "the damage changed nothing")
            path.write_text(changed)
        return "\n".join(check_pattern.check_job(self.folder, MESH))

    def test_the_undamaged_job_passes(self):
        self.assertEqual(self.mismatches_after(), "")

    def test_a_metric_a_thousandth_off(self):
        def damage(result):
            result["metrics"]["area_distortion"] *= 1.001
        self.assertIn("area_distortion", self.mismatches_after(damage))

    def test_stretch_reported_as_an_isometry(self):
        def damage(result):
            result["metrics"]["stretch_linf"] = 1.0
            result["metrics"]["stretch_l2"] = 1.0
        found = self.mismatches_after(damage)
        self.assertIn("stretch_linf", found)
        self.assertIn("stretch_l2", found)

    def test_overlaps_reported_as_none(self):
        self.assertGreater(self.result["metrics"]["overlap_share"], 0)
        def damage(result):
            result["metrics"]["overlap_share"] = 0.0
        self.assertIn("overlap_share", self.mismatches_after(damage))

    def test_one_crossing_missed(self):
        self.assertGreater(self.result["metrics"]["outline_crossings"], 0)
        def damage(result):
            result["metrics"]["outline_crossings"] -= 1
        self.assertIn("outline_crossings", self.mismatches_after(damage))

    def test_seam_sides_swapped(self):
        sides = self.result["metrics"]["seam_sides"]
        worst = max(range(len(sides)), key=lambda k: sides[k]["difference"])
        self.assertGreater(sides[worst]["difference"], 0)
        def damage(result):
            side = result["metrics"]["seam_sides"][worst]
            side["left"], side["right"] = side["right"], side["left"]
        self.assertIn(f"seam_sides[{worst}].left", self.mismatches_after(damage))

    def test_one_face_strain_off(self):
        def damage(result):
            result["metrics"]["face_max_strain"][100] *= 1.01
        self.assertIn("face_max_strain[100]", self.mismatches_after(damage))

    def test_a_notch_off_its_side(self):
        def damage(result):
            point = result["pattern"]["notches"][0]["left"]["points"][1]
            point[0] += 1e-3
        self.assertIn("pattern.notches[0].left", self.mismatches_after(damage))

    def test_seam_length_off(self):
        def damage(result):
            result["seams"]["length"] *= 1.0001
        self.assertIn("seams.length", self.mismatches_after(damage))

    def test_one_pattern_vertex_moved(self):
        def damage(result):
            # A vertex on the outline: moving an interior one keeps its fan's total area, which leaves
            # the area distortion as it was where every face of the fan is stretched (or every one shrunk).
            uses = defaultdict(int)
            for face in result["pattern"]["faces"]:
                for k in range(3):
                    uses[tuple(sorted((face[k], face[(k + 1) % 3])))] += 1
            vertex = min(a for (a, b), n in uses.items() if n == 1)
            result["pattern"]["vertices"][vertex][0] += 1e-2
        found = self.mismatches_after(damage)
        self.assertIn("pattern.obj: vt differs", found)
        self.assertIn("area_distortion", found)

    def test_obj_vt_off_in_the_last_digit_kept(self):
        def damage(text):
            line = next(line for line in text.splitlines() if line.startswith("vt "))
            u, v = line.split()[1:]
            return text.replace(line + "\n", f"vt {float(u) + 1e-4:.9g} {v}\n", 1)
        self.assertIn("pattern.obj: vt differs", self.mismatches_after(file="pattern.obj", change_text=damage))

    def test_svg_outline_corner_moved(self):
        def damage(text):
            start = text.index('<g id="outlines"')
            return text[:start] + re.sub(r'd="M([-0-9.e]+)', lambda m: f'd="M{float(m.group(1)) + 1e-3:.9g}', text[start:], count=1)
        self.assertIn("pattern.svg: outline", self.mismatches_after(file="pattern.svg", change_text=damage))

    def test_svg_cut_line_on_the_sew_line(self):
        # The first piece's cut line replaced by its sew line: no allowance left there.
        def damage(text):
            sew = re.search(r'<path data-piece="0" d="[^"]*"/>', text[text.index('<g id="outlines"'):]).group(0)
            return re.sub(r'<path data-piece="0" d="[^"]*"/>', lambda m: sew, text, count=1)
        self.assertIn("pattern.svg: cut line 0 comes nearer", self.mismatches_after(file="pattern.svg", change_text=damage))

    def test_svg_label_misnamed(self):
        def damage(text):
            return text.replace('">P1</tspan>', '">P9</tspan>', 1)
        self.assertIn("pattern.svg: piece 0 is labelled 'P9'", self.mismatches_after(file="pattern.svg", change_text=damage))

    def test_dxf_label_outside_its_piece(self):
        def damage(text):
            start = text.index("TEXT\n8\nANNOTATION\n")
            at = text.index("\n11\n", start) + len("\n11\n")
            end = text.index("\n", at)
            return text[:at] + f"{float(text[at:end]) + 1e6:.9g}" + text[end:]
        self.assertIn("pattern.dxf: the label of piece 0 lies outside it", self.mismatches_after(file="pattern.dxf", change_text=damage))

    def test_dxf_cut_line_dropped(self):
        def damage(text):
            start = text.index("0\nPOLYLINE\n8\nCUT\n")
            end = text.index("0\nSEQEND\n", start) + len("0\nSEQEND\n")
            return text[:start] + text[end:]
        self.assertIn("pattern.dxf: cut line 0 comes nearer", self.mismatches_after(file="pattern.dxf", change_text=damage))

    def test_svg_at_the_wrong_scale(self):
        def damage(text):
            return re.sub(r'width="([0-9.e]+)mm"', lambda m: f'width="{float(m.group(1)) * 10:.9g}mm"', text, count=1)
        self.assertIn("pattern.svg: size", self.mismatches_after(file="pattern.svg", change_text=damage))

    def test_dxf_seam_line_moved(self):
        def damage(text):
            return re.sub(r"(LINE\n8\nSEAM\n(?:6\nBYLAYER\n)?10\n)([-0-9.e]+)",
                          lambda m: m.group(1) + f"{float(m.group(2)) + 1e-3:.9g}", text, count=1)
        self.assertIn("pattern.dxf: a seam line", self.mismatches_after(file="pattern.dxf", change_text=damage))

    def test_dxf_outline_dropped(self):
        def damage(text):
            start = text.index("0\nPOLYLINE\n8\nOUTLINE\n")
            end = text.index("0\nSEQEND\n", start) + len("0\nSEQEND\n")
            return text[:start] + text[end:]
        self.assertIn("pattern.dxf:", self.mismatches_after(file="pattern.dxf", change_text=damage))

    def test_aama_block_of_the_last_piece_dropped(self):
        last = f"P{len(self.result['pattern']['pieces'])}"

        def damage(text):
            start = text.index(f"0\nBLOCK\n2\n{last}\n")
            end = text.index("0\nENDBLK\n", start)
            end = text.index("0\n", end + 1)
            return text[:start] + text[end:]
        self.assertIn("pattern-aama.dxf: blocks", self.mismatches_after(file="pattern-aama.dxf", change_text=damage))

    def test_aama_notch_a_tenth_of_the_allowance_along(self):
        def damage(text):
            return re.sub(r"(LINE\n8\n4\n(?:6\nBYLAYER\n)?10\n)([-0-9.e]+)(\n20\n[-0-9.e]+\n(?:30\n[-0-9.e]+\n)?11\n)([-0-9.e]+)",
                          lambda m: m.group(1) + f"{float(m.group(2)) + 1:.9g}" + m.group(3) + f"{float(m.group(4)) + 1:.9g}",
                          text, count=1)
        self.assertIn("from every notch of the result", self.mismatches_after(file="pattern-aama.dxf", change_text=damage))

    def test_marker_piece_laid_over_another(self):
        def damage(text):
            start = text.index("0\nPOLYLINE\n8\nCUT\n")
            first = text[start:text.index("0\nSEQEND\n", start) + len("0\nSEQEND\n")]
            second_start = text.index("0\nPOLYLINE\n8\nCUT\n", start + len(first))
            second_end = text.index("0\nSEQEND\n", second_start) + len("0\nSEQEND\n")
            return text[:second_start] + first + text[second_end:]
        self.assertIn("overlap", self.mismatches_after(file="pattern-marker.dxf", change_text=damage))

    def test_marker_utilisation_overstated(self):
        def damage(result):
            result["pattern"]["marker"]["utilisation"] *= 1.01
        self.assertIn("utilisation", self.mismatches_after(damage))

    def test_aama_sew_line_on_the_boundary_layer(self):
        def damage(text):
            return text.replace("0\nPOLYLINE\n8\n14\n", "0\nPOLYLINE\n8\n1\n", 1)
        self.assertIn("boundaries", self.mismatches_after(file="pattern-aama.dxf", change_text=damage))


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
