"""`clear` keeps the hertzmorph styles (issue 31, finding 4): a deck that runs, clears and runs
again, and a loop (`label` / `next` / `jump SELF`) around the whole deck with `clear` at its end,
as multi-stage decks and parameter loops are written. Before, the first command after `clear` that
named a hertzmorph style stopped with "Unrecognized pair style 'hertzmorph'". Each pass must end in
the bits of the same commands run once in a fresh process (command_order.py's two-body deck:
the pair style, the integrator and the floor, 3,000 steps).
Usage: clear.py --lmp HERTZMORPH_LMP --out DIR
"""
import argparse
import os
import sys

from command_order import ATOMS, FIXES, PAIR, RUN
from common import ATOM_FIX, BOX_DECK, run_deck

ONCE = BOX_DECK + ATOM_FIX + ATOMS + PAIR + FIXES + RUN
DECKS = {
    "once": ONCE,
    # two stages, each a whole deck, with clear between them (and after)
    "stages": ONCE + "clear\n" + ONCE + "clear\n",
    # a loop of three passes around the whole deck, clear at the end of each
    "loop": "label pass\nvariable k loop 3\n" + ONCE + "clear\nnext k\njump SELF pass\n",
}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lmp", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    states = {}
    failures = 0
    for name, deck in DECKS.items():
        code, p = run_deck(a.lmp, a.out, name, deck)
        states[name] = [line for line in p.stdout.splitlines() if line.startswith("HM_STATE")]
        if code != 0:
            failures += 1
            print(f"FAIL {name}: exit {code}\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}")
    expected = {"once": 1, "stages": 2, "loop": 3}
    reference = states["once"][0] if states["once"] else None
    for name, count in expected.items():
        got = states[name]
        if len(got) != count or reference is None or any(s != reference for s in got):
            failures += 1
            print(f"FAIL {name}: expected {count} passes each ending in '{reference}', got {got}")
        else:
            print(f"ok   {name}: {count} pass(es), each '{reference}'")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
