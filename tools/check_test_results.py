#!/usr/bin/python3
"""Gate on rostest results more strictly than catkin_test_results.

rostest reports SUCCESS with "0 tests" when a test node dies before writing its XML (an exception
escaping unittest, a node-name clash, an import error). Here every test/*.test must have produced a
result file, and every test node's rosunit XML must parse, hold at least one test case and no failure (rostest's own
XML does not always carry its test nodes' failures).
Prints one line per rostest and a closing "rostest: N passed, N failed"; exits 1 on any failure.
"""
import glob
import os
import sys
import xml.etree.ElementTree as ET


def check(results_dir, test_dir):
    problems = []
    passed = failed = 0
    for test_file in sorted(glob.glob(os.path.join(test_dir, "*.test"))):
        stem = os.path.splitext(os.path.basename(test_file))[0]
        xml_path = os.path.join(results_dir, f"rostest-test_{stem}.xml")
        with_args = sorted(glob.glob(os.path.join(results_dir, f"rostest-{stem}__*.xml")))  # add_rostest ARGS
        if not os.path.isfile(xml_path) and with_args:
            xml_path = with_args[-1]
        if not os.path.isfile(xml_path):
            problems.append(f"{stem}.test: no result file ({xml_path}); did the launch fail?")
            failed += 1
            continue
        root = ET.parse(xml_path).getroot()
        text = "".join(root.itertext())
        bad = []
        if int(root.get("errors", 0)) or int(root.get("failures", 0)):
            bad.append(f"{root.get('errors')} errors, {root.get('failures')} failures")
        if "cannot read test result file" in text:
            bad.append("a test node wrote no readable result (it died before reporting)")
        if ", 0 tests" in text:
            bad.append("a test node ran 0 tests")
        for unit in sorted(glob.glob(os.path.join(results_dir, "rosunit-*.xml"))):
            if os.path.basename(unit)[len("rosunit-"):-len(".xml")] not in text:
                continue   # another rostest's test node
            try:
                u = ET.parse(unit).getroot()
            except ET.ParseError:
                continue   # reported above as "cannot read test result file"
            if int(u.get("errors", 0)) or int(u.get("failures", 0)):
                bad.append(f"{os.path.basename(unit)}: {u.get('errors')} errors, {u.get('failures')} failures")
        if bad:
            problems.append(f"{stem}.test: " + "; ".join(bad))
            failed += 1
            print(f"  FAIL {stem}.test")
        else:
            passed += 1
            print(f"  ok   {stem}.test")
    for p in problems:
        print("  " + p)
    print(f"rostest: {passed} passed, {failed} failed")
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(check(sys.argv[1], sys.argv[2]))
