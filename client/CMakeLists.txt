# hppm::client and the hppm CLI
