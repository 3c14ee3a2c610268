<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS for bench/dds_bench.sh's "ddsperf tuned" row: the UDP settings evoloop gives Fast
     DDS (participants/common/participant.cc: 4 MiB socket buffers, datagrams up to 64 KB), and a
     writer history cache that may hold several 1.5 MB samples, instead of Cyclone's defaults
     (1 MiB receive buffer, 14720 B datagrams of 1344 B fragments, WHC from 30 kB up to 500 kB). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain>
    <General>
      <MaxMessageSize>65500B</MaxMessageSize>
      <FragmentSize>62000B</FragmentSize>
    </General>
    <Internal>
      <SocketReceiveBufferSize min="4MB"/>
      <SocketSendBufferSize min="4MB"/>
      <Watermarks>
        <WhcHigh>8MB</WhcHigh>
        <WhcHighInit>8MB</WhcHighInit>
        <WhcAdaptive>false</WhcAdaptive>
      </Watermarks>
    </Internal>
  </Domain>
</CycloneDDS>
