// A lighting value read twice: the passes cost model draws diffuse() at each read (4 passes), the time model
// draws it once, saves it and restores it twice (6 passes, one lighting pass fewer). `mpshade compile
// corpus/samples/diffuse_used_twice.isl --cost-model time --explain` shows the choice.
surface diffuse_used_twice() {
  FB = diffuse();
  varying color light = FB;
  FB = texture("noise");
  FB *= light;
  FB *= 0.5;
  FB += light;
}
