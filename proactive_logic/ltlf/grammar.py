"""The property grammar (docs/properties.md), in Lark's notation, and the parser's options.

The parser is built from it once, by Lark's standalone generator, and stored in
:mod:`.parser_tables` (``python -m proactive_logic.ltlf.standalone`` after a change
here; tests/test_startup.py checks the stored parser is this grammar's): a command
that reads a property loads stored tables instead of building them.
"""

GRAMMAR = r"""
?start: formula
?formula: disj | disj IMPLIES formula           -> implies
?disj: conj | disj "|" conj                     -> or_
?conj: until | conj "&" until                   -> and_
?until: unary | unary "U" until                 -> until
?unary: primary
      | "!" unary                               -> not_
      | "X" unary                               -> next
      | "F" unary                               -> eventually
      | "G" unary                               -> always
      | "F" WITHIN unary                        -> eventually_within
      | "G" WITHIN unary                        -> always_within
?primary: "(" formula ")"
        | "true"                                -> true
        | "false"                               -> false
        | QUANTITY CMP NUMBER                   -> compare
        | NAME arguments?                       -> atom
arguments: "(" term ("," term)* ")"
term: NAME arguments? | INT
IMPLIES: "->"
WITHIN.2: /<=\s*[0-9]+/
QUANTITY.2: /(des|eq)\b/
CMP: "<=" | ">=" | "!=" | "<" | ">" | "="
NUMBER: /[0-9]+(\.[0-9]+)?(\/[0-9]+)?/
NAME: /[a-z_][a-zA-Z0-9_]*(-[a-zA-Z0-9_]+)*/
INT: /-?[0-9]+/
%import common.WS
%ignore WS
"""

OPTIONS = {"parser": "lalr", "propagate_positions": True, "maybe_placeholders": False}
