#!/usr/bin/python3
"""Lists the longest C++ functions: function_lengths.py [--over N] FILE...

A function is a line that opens a body with '{' after a parameter list
(not if/for/while/switch/catch, not a lambda inside a body); its length is
the number of lines to its matching '}'. A heuristic for review, not a
parser: strings and comments with braces in them are skipped roughly.
"""
import re
import sys

CONTROL = re.compile(r'^\s*(if|for|while|switch|catch|else|do|return|case)\b')
SIGNATURE = re.compile(r'[A-Za-z_~][\w:<>,\s\*&]*\([^;]*\)\s*(const)?\s*(noexcept)?\s*(requires.*)?(->.*)?\{\s*$')


def strip(line):
    line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
    line = re.sub(r"'(\\.|[^'\\])*'", "''", line)
    return line.split('//')[0]


def functions(path):
    lines = open(path, encoding='utf-8').read().split('\n')
    out, depth, i = [], 0, 0
    while i < len(lines):
        code = strip(lines[i])
        # a signature may span lines: join up to 4 lines ending here
        joined = ' '.join(strip(l).strip() for l in lines[max(0, i - 3):i + 1])
        if code.rstrip().endswith('{') and not CONTROL.match(code) and '=' not in code.split('(')[0] \
                and SIGNATURE.search(joined) and 'struct ' not in code and 'class ' not in code \
                and 'namespace' not in code and '[' not in code.split('(')[0]:
            start, d, j = i, 0, i
            while j < len(lines):
                c = strip(lines[j])
                d += c.count('{') - c.count('}')
                if d <= 0 and j > start:
                    break
                if d <= 0 and j == start and c.count('{') and c.count('}'):
                    break
                j += 1
            name = re.search(r'([~\w:]+)\s*\(', joined)
            out.append((j - start + 1, path, start + 1, name.group(1) if name else '?'))
            i = j + 1
            continue
        i += 1
    return out


def main(argv):
    over = 0
    if len(argv) > 2 and argv[1] == '--over':
        over, argv = int(argv[2]), argv[2:]
    rows = []
    for p in argv[1:]:
        rows += functions(p)
    rows.sort(reverse=True)
    for n, p, line, name in rows:
        if n > over:
            print(f'{n:5d}  {p}:{line}  {name}')
    return 0


if __name__ == '__main__':
    try:
        sys.exit(main(sys.argv))
    except BrokenPipeError:  # the reader (head) has what it wanted
        sys.exit(0)
