// A header with an error, to show the include chain of a diagnostic inside an included file.
uniform float from_header = "text";
