// Declaration diagnostics (spec III, IX, XI).
uniform float g = 1;
uniform float g = 2;
parameter string ps = "a";
varying color va[2];
varying matrix vm;
varying float vf;
uniform float arr[];
uniform float three[3] = {1, 2};
uniform float notlist[2] = 1;
uniform color shortc = {1, 2, 3};
uniform float flist = {1};
uniform float parr[2] = (1, 2);
uniform float FB = 1;
table empty = {};
uniform float sin(uniform float x = 1) { return x; }
uniform float nodefault(uniform float x) { return x; }
uniform float vformal(varying color v = 1) { return 1; }
varying float vfunc() { }
uniform float noreturn() { }
surface decl_errors()
{
  varying color a = texture("t");
  uniform float x;
  {
    uniform color x;
  }
  uniform float x;
}
surface second() { }
// EXPECT: decl_errors.isl:3:15: error: redefinition of 'g'
// EXPECT: decl_errors.isl:2:15: note: previous definition is here
// EXPECT: decl_errors.isl:4:1: error: strings are always uniform (spec III), not parameter
// EXPECT: decl_errors.isl:5:1: error: there are no varying arrays
// EXPECT: decl_errors.isl:6:1: error: there are no varying matrices
// EXPECT: decl_errors.isl:7:1: error: varying float variables (an isl+ extension: use --dialect isl+ or a .islp file); isl's only varying type is varying color
// EXPECT: decl_errors.isl:8:15: error: array 'arr' needs a size or a {…} list of initial values
// EXPECT: decl_errors.isl:9:26: error: the initial value of 'three' has 2 elements, but the array has 3
// EXPECT: decl_errors.isl:10:28: error: the initial value of 'notlist' must be a {…} list of 2 elements
// EXPECT: decl_errors.isl:11:24: error: the initial value of 'shortc': a color list needs 4 values, not 3
// EXPECT: decl_errors.isl:12:23: error: the initial value of 'flist': a list initialises an array, a color (4 values) or a matrix (16 values), not a float
// EXPECT: decl_errors.isl:13:25: error: the initial value of 'parr': an array is initialised with {…}, not (…)
// EXPECT: decl_errors.isl:14:15: error: 'FB' is predefined and cannot be redeclared
// EXPECT: decl_errors.isl:15:1: error: table 'empty' has no entries
// EXPECT: decl_errors.isl:16:15: error: 'sin' is a built-in function and cannot be redefined
// EXPECT: decl_errors.isl:17:39: error: formal parameter 'x' needs a default value (spec XI: initial values are required)
// EXPECT: decl_errors.isl:18:23: error: formal parameter 'v' cannot be varying (spec XI: formal parameters are uniform or parameter)
// EXPECT: decl_errors.isl:19:1: error: a function can return varying color, not varying float
// EXPECT: decl_errors.isl:20:15: error: function 'noreturn' returning uniform float must end with 'return value;' (only varying color functions may omit it)
// EXPECT: decl_errors.isl:23:21: error: in isl a varying variable can only be initialised with FB (varying color a = FB;) (an isl+ extension: use --dialect isl+ or a .islp file)
// EXPECT: decl_errors.isl:28:17: error: redefinition of 'x'
// EXPECT: decl_errors.isl:24:17: note: previous definition is here
// EXPECT: decl_errors.isl:30:9: error: only one shader can be defined per file (spec II.A); 'decl_errors' is already defined
// EXPECT: decl_errors.isl:21:9: note: first shader defined here
