// Figure 3 of Peercy et al. 2000 (bump), as printed, in the older forms: a parenthesised 16-number
// list as matrix value, the chained assignment m[0][3] = m[1][3] = m[2][3] = 0., and
// FB = transform(FB, m). OCR repairs: "m(0][3]", "m([3][3]" and "m(3][2]" are m[0][3], m[3][3],
// m[3][2]; "O." is 0.; "\m" is m; the second default (printed `")`) is the empty string "".
uniform matrix It = (0,0,0,0,
                     0,0,0,0,1,1,1,0,0,0,0,1);
surface bump(uniform string b="";
             uniform string tx = "") {
  uniform matrix m;
  FB = texture(b);
  m = objectmatrix;
  m[0][3] = m[1][3] = m[2][3] = 0.;
  m[3][3] = m[3][0] = m[3][1] = 0.;
  m[3][2] = 0.;

  m = It*m*translate(-1,-1,-1)*
      scale(2,2,2);

  FB = transform(FB,m);

  FB *= texture(tx);
}
