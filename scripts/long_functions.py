#!/usr/bin/env python3
"""List C/C++ function bodies longer than N lines (brace counting; comments, strings and
preprocessor lines stripped). Usage: scripts/long_functions.py 80 $(git ls-files '*.cpp' '*.hpp').
A function = a brace block opened at namespace/class/extern scope whose header has '(' ... ')'
and is not a class/struct/enum/namespace/initializer. Lambdas at namespace scope count too."""
import re, sys

def strip(src):
    out = []; i = 0; n = len(src)
    while i < n:
        c = src[i]
        if src.startswith('//', i):
            j = src.find('\n', i); j = n if j < 0 else j
            out.append(' ' * (j - i)); i = j
        elif src.startswith('/*', i):
            j = src.find('*/', i + 2); j = n if j < 0 else j + 2
            out.append(re.sub(r'[^\n]', ' ', src[i:j])); i = j
        elif c == 'R' and src.startswith('R"', i) and (i == 0 or not (src[i-1].isalnum() or src[i-1]=='_')):
            k = src.find('(', i + 2); delim = src[i+2:k]
            j = src.find(')' + delim + '"', k); j = n if j < 0 else j + len(delim) + 2
            out.append('""' + re.sub(r'[^\n]', ' ', src[i+2:j])); i = j
        elif c == '"' or (c == "'" and not (i > 0 and src[i-1].isalnum())):
            j = i + 1
            while j < n and src[j] != c:
                j += 2 if src[j] == '\\' else 1
            out.append(c + re.sub(r'[^\n]', ' ', src[i+1:j]) + c); i = j + 1
        else:
            out.append(c); i += 1
    txt = ''.join(out)
    return re.sub(r'(?m)^[ \t]*#.*$', lambda m: ' ' * len(m.group()), txt)

def functions(path):
    text = strip(open(path, encoding='utf-8', errors='replace').read())
    stack = []  # kinds: 'scope' (namespace/class/extern), 'fn', 'other'
    header_start = 0
    res = []
    for m in re.finditer(r'[{};]', text):
        ch = m.group(); pos = m.start()
        if ch == ';':
            if all(k[0] == 'scope' for k in stack): header_start = pos + 1
            continue
        if ch == '{':
            if all(k[0] == 'scope' for k in stack):
                hdr = text[header_start:pos]
                h = ' '.join(hdr.split())
                if re.search(r'\b(namespace|class|struct|union|enum)\b[^()]*$', h) or re.match(r'^\s*extern\s+"C"\s*$', h) or 'extern ""' in h and '(' not in h:
                    kind = 'scope'
                elif '(' in h and ')' in h and not re.search(r'=\s*$', h) and not re.search(r'=\s*[^\[(]*\{?$', h.split(')')[-1]):
                    kind = 'fn'
                else:
                    kind = 'other'
                stack.append((kind, header_start, pos))
                if kind == 'scope': header_start = pos + 1
                stack_kinds = None
            else:
                stack.append(('inner', 0, pos))
            # normalise stack entries
            continue
        if ch == '}':
            if not stack: continue
            kind, hs, bp = stack.pop()
            if kind == 'fn':
                # header line = first non-blank line of header
                hl = text.count('\n', 0, hs) + 1 + (len(text[hs:bp]) - len(text[hs:bp].lstrip('\n \t')) and text[hs:bp][:len(text[hs:bp]) - len(text[hs:bp].lstrip())].count('\n'))
                el = text.count('\n', 0, pos) + 1
                name = re.findall(r'([~\w:]+(?:operator\S*)?)\s*\(', ' '.join(text[hs:bp].split()))
                res.append((el - hl + 1, hl, el, name[0] if name else '?'))
            if all(k[0] == 'scope' for k in stack): header_start = pos + 1
    return res

def main():
    limit = int(sys.argv[1]); files = sys.argv[2:]
    for f in files:
        for ln, a, b, name in functions(f):
            if ln > limit: print(f'{ln:5d}  {f}:{a}-{b}  {name}')

if __name__ == '__main__':
    main()
