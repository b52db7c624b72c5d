"""An installed vantage (pip install .): importable from outside the source tree, and its next
view from start A is what `vantage plan` prints. usage: smoke.py BUNDLE VANTAGE_BINARY"""
import json
import subprocess
import sys

import vantage

bundle_path, binary = sys.argv[1:3]
assert "site-packages" in vantage.__file__, vantage.__file__
b = vantage.Bundle(bundle_path)
mine = vantage.Search(b).next_view((1.0, 1.0, 0.0))
theirs = json.loads(subprocess.run([binary, "plan", bundle_path, "--pose", "1.0,1.0,0.0"],
                                   check=True, capture_output=True, text=True).stdout)
assert mine == theirs, (mine, theirs)
print("installed vantage at %s: next view %d, as vantage plan" % (vantage.__file__,
                                                                 mine["viewpoint"]["index"]))
