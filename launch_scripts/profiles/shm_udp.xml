<?xml version="1.0" encoding="UTF-8"?>
<!-- Shared memory on one host, UDPv4 between hosts, both sized for 1.5 MB RGB-D frames.
     The same as evoloop's built-in transports (used when no profile is given); a starting point
     for your own. Use: FASTRTPS_DEFAULT_PROFILES_FILE=this.xml, or -(-)profile this.xml. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>evoloop_shm</transport_id>
        <type>SHM</type>
        <!-- Several full frames; Fast DDS's builtin segment is only 512 KiB. -->
        <segment_size>16777216</segment_size>
        <maxMessageSize>4194304</maxMessageSize>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>evoloop_udp</transport_id>
        <type>UDPv4</type>
        <!-- The kernel caps these at net.core.wmem_max / rmem_max: raise those on both hosts. -->
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="evoloop_shm_udp" is_default_profile="true">
      <rtps>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <userTransports>
          <transport_id>evoloop_shm</transport_id>
          <transport_id>evoloop_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
