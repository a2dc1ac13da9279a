"""The README's Mermaid statechart is the transition table, row for row."""
import os
import re

README = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "README.md")


def test_mermaid_statechart_matches_the_table(table):
    with open(README) as f:
        text = f.read()
    block = text.split("```mermaid", 1)[1].split("```", 1)[0]
    edges = set()
    for line in block.splitlines():
        m = re.match(r"\s*(\w+) --> (\w+): (\w+)( \[e-switch released\])?\s*$", line)
        if m:
            edges.add((m.group(1), m.group(3), "E_SWITCH_RELEASED" if m.group(4) else None, m.group(2)))
    rows = {(r.state, r.event, r.guard, r.next_state) for r in table.transitions}
    assert edges == rows
