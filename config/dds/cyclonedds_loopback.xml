<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS on loopback only, without multicast: for tests and the one-machine demo.
     Use: CYCLONEDDS_URI=file://$PWD/config/dds/cyclonedds_loopback.xml (or ros2.dds_config). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Internal>
      <!-- Up to 4 MB (never required): with the default, 640x480 images sent back to back
           lose fragments. -->
      <SocketReceiveBufferSize min="default" max="4MB"/>
    </Internal>
    <Discovery>
      <!-- 0.10.2 defaults to none (one random port), which unicast discovery cannot find. -->
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
