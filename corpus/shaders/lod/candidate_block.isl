// Olano and Kuehne, "Level-of-Detail Shaders", Figure 2: the candidate blocks for simplification,
// (b): a block split by a conditional. The figure shows only the statements; mpshade wraps them in a
// surface shader. time is one of the paper's uniform globals, so this if is a uniform conditional.
surface candidate_block() {
  FB=diffuse();
  if (time<10)
    FB*=texture("tex");
}
