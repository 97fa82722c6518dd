<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Eclipse Cyclone DDS 0.10 (ROS 2 Humble's rmw_cyclonedds_cpp) on 127.0.0.1 only, without
  multicast, so it finds helixd's Fast DDS participants (config/dds/loopback.xml). Use it with
  CYCLONEDDS_URI=file://$PWD/config/dds/cyclone_loopback.xml.
  - Without multicast, Cyclone finds others only through its peers: 127.0.0.1, whose ports it
    derives from participant indices 0 .. MaxAutoParticipantIndex (the same 7400 + 250 * domain
    + 10 + 2 * index that Fast DDS uses).
  - ParticipantIndex auto: Cyclone takes the first free index, so Fast DDS's initial peers (ids
    0..15 in loopback.xml) reach it; MaxAutoParticipantIndex must stay above the number of
    participants on the domain.
  A first match can take up to one discovery period (Fast DDS's announcement, 250 ms here).
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
