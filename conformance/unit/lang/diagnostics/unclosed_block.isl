// A block that is never closed: one error per open brace, each with a note at the brace.
// EXPECT: unclosed_block.isl:11:1: error: expected '}' at end of file
// EXPECT: unclosed_block.isl:9:18: note: to match this '{'
// EXPECT: unclosed_block.isl:11:1: error: expected '}' at end of file
// EXPECT: unclosed_block.isl:7:1: note: to match this '{'
surface unclosed()
{
  FB = 1;
  if (FB[0] > 0) {
    FB = 0;
