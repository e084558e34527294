"""Print `name==version` pins from a `pip install --dry-run --report` file (used by `setup_env.sh lock`)."""
import json
import sys

with open(sys.argv[1]) as report:
    items = json.load(report)["install"]
for item in sorted(items, key=lambda i: i["metadata"]["name"].lower()):
    print(f'{item["metadata"]["name"]}=={item["metadata"]["version"]}')
