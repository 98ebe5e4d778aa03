active:
  sigma0: &x 9 MPa
  mu: 0.5
passive: {K: *x}
