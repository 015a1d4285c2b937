# A vehicle parameter that is not a number.
vehicle:
  a_comb_max: .nan
