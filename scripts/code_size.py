#!/usr/bin/env python3
"""Prints the longest functions and the largest files of a source tree.

Usage: scripts/code_size.py [ROOT] [DIR ...]   (default: . app controllers)
A function is a brace block opened at the end of a line that reads like a
definition (a name and a parameter list, not a control statement, class or
namespace) at file scope or class scope; its length is its line count,
signature to closing brace. Good enough to compare two revisions of one tree.
"""
import os
import re
import sys

CONTROL = re.compile(r'^\s*(if|for|while|switch|catch|do|else|try)\b')
NOT_FUNCTION = re.compile(r'\b(namespace|class|struct|enum|union)\b|=\s*\{?$|^\s*(\}|\]|\))')


def strip(line):
    line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
    line = re.sub(r"'(\\.|[^'\\])*'", "''", line)
    return line.split('//')[0]


def functions(path):
    lines = open(path, encoding='utf-8', errors='replace').read().split('\n')
    out = []
    depth = 0
    scope = []  # depth at which each open block started and whether it is a function
    start = None
    for i, raw in enumerate(lines):
        line = strip(raw)
        for ch in line:
            if ch == '{':
                head = line[:line.index('{')] if '{' in line else line
                # The signature may span lines: look back to the last ; or } or {.
                j, sig = i, head
                while j > 0 and not re.search(r'[;{}]\s*$', strip(lines[j - 1])) and i - j < 6 and sig.count('(') <= sig.count(')') and '(' not in sig:
                    j -= 1
                    sig = strip(lines[j]) + ' ' + sig
                in_function = any(f for _, f in scope)
                is_fn = (not in_function and '(' in sig and not CONTROL.search(sig) and not NOT_FUNCTION.search(sig.strip()))
                scope.append((j, is_fn))
                depth += 1
            elif ch == '}':
                if scope:
                    j, is_fn = scope.pop()
                    if is_fn:
                        name = re.sub(r'\s+', ' ', strip(lines[j]).strip())[:90]
                        out.append((i - j + 1, path, j + 1, name))
                depth -= 1
    return out


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else '.'
    dirs = sys.argv[2:] or ['app', 'controllers']
    fns, files = [], []
    for d in dirs:
        for base, _, names in os.walk(os.path.join(root, d)):
            for n in names:
                if n.endswith(('.cc', '.h')):
                    p = os.path.join(base, n)
                    files.append((sum(1 for _ in open(p, encoding='utf-8', errors='replace')), os.path.relpath(p, root)))
                    fns += [(l, os.path.relpath(p, root), at, name) for l, p, at, name in functions(p)]
    fns.sort(reverse=True)
    files.sort(reverse=True)
    print('longest functions:')
    for l, p, at, name in fns[:5]:
        print(f'  {l:4d} lines  {p}:{at}  {name}')
    print('largest files:')
    for l, p in files[:5]:
        print(f'  {l:4d} lines  {p}')


if __name__ == '__main__':
    main()
