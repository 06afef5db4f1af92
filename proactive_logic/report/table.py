"""Aligned plain-text tables whose cells may span several lines."""

from __future__ import annotations


def render(headers: list[str], rows: list[list[str]]) -> str:
    split_rows = [[cell.split("\n") for cell in row] for row in rows]
    widths = [len(h) for h in headers]
    for row in split_rows:
        for i, lines in enumerate(row):
            widths[i] = max(widths[i], *(len(line) for line in lines))
    rule = "-+-".join("-" * w for w in widths)
    out = [_line(headers, widths), rule]
    ruled = any(len(lines) > 1 for row in split_rows for lines in row)  # rows of one line need no rules
    for n, row in enumerate(split_rows):
        height = max(len(lines) for lines in row)
        for j in range(height):
            out.append(_line([lines[j] if j < len(lines) else "" for lines in row], widths))
        if ruled and n != len(split_rows) - 1:
            out.append(rule)
    return "\n".join(out)


def _line(cells: list[str], widths: list[int]) -> str:
    return " | ".join(cell.ljust(w) for cell, w in zip(cells, widths)).rstrip()
