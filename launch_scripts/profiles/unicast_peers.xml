<?xml version="1.0" encoding="UTF-8"?>
<!-- Robot <-> workstation without multicast (multicast is unreliable over Wi-Fi): discovery
     goes only to the listed peers. Copy this file and list, in initialPeersList, the address of
     every other host (on the robot: the workstation; on the workstation: the robot). Ports are
     derived from the domain id. The 127.0.0.1 peer keeps participants on the same host in touch.
     Cyclone DDS participants need the same peers in their own configuration
     (Discovery/Peers/Peer address="..."). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>evoloop_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="evoloop_unicast_peers" is_default_profile="true">
      <rtps>
        <builtin>
          <!-- An empty unicast locator list entry: listen on every interface, no multicast. -->
          <metatrafficUnicastLocatorList>
            <locator/>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
            <!-- <locator><udpv4><address>ROBOT_OR_WORKSTATION_ADDRESS</address></udpv4></locator> -->
          </initialPeersList>
        </builtin>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <userTransports>
          <transport_id>evoloop_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
