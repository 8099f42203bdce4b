<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS profile for hppmd and its clients on a robot or workstation network, and for
     containers run with network_mode: host. Discovery by multicast (SPDP) on the interface
     Cyclone picks automatically (to pin one, replace autodetermine="true" by name="eth0").
     Not used by tests or CI: those use cyclonedds-loopback.xml only. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true"/>
      </Interfaces>
      <AllowMulticast>default</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>120</MaxAutoParticipantIndex>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize max="8MB"/>
    </Internal>
  </Domain>
</CycloneDDS>
