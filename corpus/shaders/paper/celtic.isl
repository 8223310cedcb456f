// Figure 3 of Peercy et al. 2000, top shader (celtic), as printed. OCR repairs: "FB =1," is "FB = 1;",
// the texture name " celtic" has its stray leading space removed, and the closing brace is added.
surface celtic() {
  varying color a;
  FB = diffuse;
  FB *= color(.5,.2,0.,1.);
  a=FB;
  FB = specular(30.);
  FB += a;
  FB *= texture("celtic");
  a=FB;
  FB = 1;
  FB -= texture("celtic");
  FB *= texture("silk");
  FB *=.15;
  FB += a;
}
