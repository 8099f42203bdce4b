# hppm::server and hppmd (filled in by the service work)
