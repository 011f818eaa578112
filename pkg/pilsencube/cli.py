"""``pilsencube`` command line: a thin wrapper over the API."""
import argparse
import json
import sys

from .reproduce import format_table, reproduce


def main(argv=None):
    parser = argparse.ArgumentParser(prog="pilsencube", description="PilsenCUBE optical attitude tools")
    sub = parser.add_subparsers(dest="command", required=True)
    rep = sub.add_parser("reproduce", help="every thesis number next to the package's value")
    rep.add_argument("--json", action="store_true", help="print a JSON list of records")
    args = parser.parse_args(argv)
    if args.command == "reproduce":
        records = reproduce()
        if args.json:
            json.dump([r.as_dict() for r in records], sys.stdout, indent=1, allow_nan=True)
            sys.stdout.write("\n")
        else:
            print(format_table(records))
    return 0


if __name__ == "__main__":
    sys.exit(main())
