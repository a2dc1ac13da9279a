#!/usr/bin/env python3
"""Draws the running ROS graph (nodes and the topics between them) like rqt_graph does, from the
master's system state, as Graphviz DOT and, with Graphviz's `dot` installed, as PNG.

    tools/node_graph.py OUT.png [--exclude TOPIC ...] [--hide-node NODE ...] [--title TEXT]

Used to make the README's picture from a running demo in mowing mode (ROS_MASTER_URI of that
demo). Infrastructure topics (/rosout, /clock, /tf, /tf_static, /diagnostics) are left out
unless asked for, as rqt_graph's "hide debug" does.
"""
import argparse
import os
import subprocess
import sys

import rosgraph

HIDDEN = ("/rosout", "/rosout_agg", "/clock", "/tf", "/tf_static", "/diagnostics")


def system_graph(master, hidden, hidden_nodes=frozenset()):
    publishers, subscribers, _ = master.getSystemState()
    edges = set()
    topics = set()
    for registrations, node_to_topic in ((publishers, True), (subscribers, False)):
        for topic, nodes in registrations:
            if topic in hidden:
                continue
            topics.add(topic)
            edges.update((node, topic) if node_to_topic else (topic, node) for node in nodes if node not in hidden_nodes)
    # a topic nobody reads or nobody writes is noise in a picture of the data flow
    linked = {t for t in topics if any(a == t for a, _ in edges) and any(b == t for _, b in edges)}
    return {(a, b) for a, b in edges if (a in linked or b in linked)}, linked


def to_dot(edges, topics, title):
    lines = ["digraph rosgraph {", "  rankdir=LR;", f'  label="{title}"; labelloc=t; fontsize=20;',
             '  node [fontname="Helvetica", fontsize=10];']
    nodes = {x for edge in edges for x in edge} - topics
    for node in sorted(nodes):
        lines.append(f'  "{node}" [shape=ellipse, style=filled, fillcolor="#d8e8ff"];')
    for topic in sorted(topics):
        lines.append(f'  "{topic}" [shape=box, fontsize=9, color="#888888"];')
    for a, b in sorted(edges):
        lines.append(f'  "{a}" -> "{b}";')
    lines.append("}")
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", help="PNG path (the .dot is written beside it)")
    parser.add_argument("--show", action="append", default=[], help="draw this hidden topic anyway")
    parser.add_argument("--exclude", action="append", default=[], help="leave this topic out too")
    parser.add_argument("--hide-node", action="append", default=[], help="leave this node out (e.g. a test's observer)")
    parser.add_argument("--title", default="Rosshaun: the running node graph")
    args = parser.parse_args()
    master = rosgraph.Master("/rosshaun_node_graph")
    if not rosgraph.is_master_online():
        sys.exit(f"node_graph: no ROS master at {rosgraph.get_master_uri()}")
    hidden = (set(HIDDEN) - set(args.show)) | set(args.exclude)
    edges, topics = system_graph(master, hidden, set(args.hide_node))
    dot = to_dot(edges, topics, args.title)
    dot_path = os.path.splitext(args.out)[0] + ".dot"
    with open(dot_path, "w") as f:
        f.write(dot)
    subprocess.run(["dot", "-Tpng", "-Gdpi=80", dot_path, "-o", args.out], check=True)
    print(f"node_graph: {len(edges)} edges, {len(topics)} topics -> {args.out}")


if __name__ == "__main__":
    main()
