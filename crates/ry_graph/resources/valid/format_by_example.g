# The .g format by example: one node per construct (behaviour.md §G1).
# A '#' starts a comment that runs to the end of the line.

## keys
plain: 1
with-dash_and.dot/slash: 2        # '-', '.', '/' and '_' are key characters
"a quoted key": 3                  # quotes are stripped; spaces are kept for non-graph values
two words: 4                       # unquoted keys may contain spaces too
3SkZ: {}                           # a key may start with a digit
equals = 5                         # '=' works like ':'

## separators: ',' and ';' are optional, doubled ones are harmless
s1: 1, s2: 2; s3: 3 s4: 4,, s5: 5

## values
bool_word: true
bool_word_capital: False
bool_bang!                         # 'key!' is false
bool_bare                          # a key without value is true
bool_colon_eol:
bool_tilde: ~
bool_not: !
number_int: 3
number_neg_exp: -1.5e-1
number_leading_dot: .5
number_trailing_dot: 2.
number_exp_plus: 1E+3
string_word: hingeX
string_path: /usr/share/x
string_double: "t(0 0 .6) d(90 0 0 1)"
string_single: 'it says "hi"'
string_hash: "#not a comment"
string_multiline: "line one
line two"
file_token: <meshes/link0.h5>
file_absolute: </tmp/x.obj>
refs: (plain two)

## arrays
numbers_spaces: [1 2 3]
numbers_commas: [1, 2, 3]
numbers_mixed: [1,2 ,3]
numbers_rows: [1 2; 3 4]
numbers_plus: [+1.5 0. .5]
numbers_multiline: [ 1  # one
                     2 ]
numbers_empty: []
strings_unquoted: [abc, def]
strings_spaces: [c, d e]
strings_quoted: ["x y", 'z']
nested: [[1 2] [3], []]

## sub-graphs, parents and tags
base: { shape: box, size: [.1 .2 .3], logical: { is_gripper }, nested: { deeper: { deepest: 1 } } }
link1 (base): { Q: "t(0 0 .1)" }
joint1(link1): { joint: hingeZ }   # no space needed before '('
multi (base link1): {}             # several parents are space separated
frame tagged: { x: 1 }             # leading words of a sub-graph key become tags
"quoted name": {}                  # a quoted key is one name (RAI would split off tags)
old_style {                        # the ':' before '{' may be left out
  a: 1
  b
}
array_no_colon [4 5]               # ... also before '['
(base): { unnamed }                # an unnamed node: empty key with a parent list
