<?xml version="1.0" encoding="UTF-8"?>
<!-- DDS Security for hppm (Cyclone DDS's standard plugins, shipped in Debian's libddsc0debian).
     A fragment: give it after a network profile in CYCLONEDDS_URI, e.g.
       CYCLONEDDS_URI=file:///etc/hppm/cyclonedds-host.xml,file:///etc/hppm/security/cyclonedds-secure.xml
     Cyclone merges the two. The files come from make-pki.sh: HPPM_SECURITY_DIR is its --out
     directory, HPPM_IDENTITY the identity this process runs as (its folder under identities/).
     Cyclone expands both variables when it reads this file; a participant whose files are
     missing or do not verify is not created (hppmd exits 1, the CLI exits 9). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <Security>
      <Authentication>
        <IdentityCA>file:${HPPM_SECURITY_DIR}/identity_ca.pem</IdentityCA>
        <IdentityCertificate>file:${HPPM_SECURITY_DIR}/identities/${HPPM_IDENTITY}/cert.pem</IdentityCertificate>
        <PrivateKey>file:${HPPM_SECURITY_DIR}/identities/${HPPM_IDENTITY}/key.pem</PrivateKey>
      </Authentication>
      <AccessControl>
        <PermissionsCA>file:${HPPM_SECURITY_DIR}/permissions_ca.pem</PermissionsCA>
        <Governance>file:${HPPM_SECURITY_DIR}/governance.p7s</Governance>
        <Permissions>file:${HPPM_SECURITY_DIR}/identities/${HPPM_IDENTITY}/permissions.p7s</Permissions>
      </AccessControl>
    </Security>
  </Domain>
</CycloneDDS>
