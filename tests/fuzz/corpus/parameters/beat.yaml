active:
  sigma0: 8.5 MPa   # peak active stress
  mu: 0.38
passive:
  K: 10000 kPa
lv:
  R_p: 70
  P_ve: 48 mmHg
beat:
  period: 930 ms
