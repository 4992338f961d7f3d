<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS (2.9) on loopback only: UDPv4 on 127.0.0.1, no shared memory, no multicast; the
     counterpart of cyclonedds_loopback.xml, for tests and the one-machine demo.
     Use: FASTRTPS_DEFAULT_PROFILES_FILE=$PWD/config/dds/fastdds_loopback.xml, or give the file
     to tofguard_fastdds_peer's profile option. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>udp_loopback</transport_id>
        <type>UDPv4</type>
        <!-- 4 MiB (net.core.rmem_max here): with the default 208 KiB, back-to-back samples of a
             megabyte lose fragments (2 of 4 clouds of 1.2 MB arrived; with 4 MiB, all 4). -->
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="loopback" is_default_profile="true">
      <rtps>
        <!-- Without this the built-in shared-memory and UDP transports are added as well. -->
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <!-- Without a metatraffic unicast locator the participant still joins 239.255.0.1. -->
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <!-- Unicast discovery: the first participant indices' ports on 127.0.0.1. -->
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
