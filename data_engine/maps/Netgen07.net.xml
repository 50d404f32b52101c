<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-15T15:10:50.478623+00:00 by Eclipse SUMO netgenerate 1.28.0
<netgenerateConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netgenerateConfiguration.xsd">

    <random_network>
        <rand value="true"/>
        <rand.iterations value="40"/>
        <rand.max-distance value="140"/>
        <rand.min-distance value="70"/>
        <rand.min-angle value="60"/>
    </random_network>

    <output>
        <output-file value="/tmp/netgen.net.xml"/>
    </output>

    <processing>
        <random-lanenumber value="true"/>
    </processing>

    <building_defaults>
        <default.lanenumber value="2"/>
        <default.speed value="13.89"/>
        <default.junctions.radius value="8"/>
    </building_defaults>

    <tls_building>
        <tls.guess value="true"/>
    </tls_building>

    <random_number>
        <seed value="7"/>
    </random_number>

</netgenerateConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="224.37,628.73" convBoundary="0.00,0.00,598.13,906.52" origBoundary="-224.37,-628.73,373.77,277.80" projParameter="!"/>

    <edge id=":1_0" function="internal">
        <lane id=":1_0_0" index="0" speed="8.24" length="17.94" shape="221.85,644.97 220.41,639.65 217.93,636.45 214.40,635.36 209.82,636.39"/>
    </edge>
    <edge id=":1_1" function="internal">
        <lane id=":1_1_0" index="0" speed="13.89" length="27.35" shape="221.85,644.97 220.85,637.83 219.51,631.25 217.09,625.22 212.87,619.72"/>
    </edge>
    <edge id=":1_2" function="internal">
        <lane id=":1_2_0" index="0" speed="13.89" length="33.25" shape="221.85,644.97 222.03,636.39 223.94,626.83 226.43,618.24 228.34,612.58"/>
    </edge>
    <edge id=":1_3" function="internal">
        <lane id=":1_3_0" index="0" speed="3.65" length="1.44" shape="225.02,644.51 225.64,643.21"/>
    </edge>
    <edge id=":1_16" function="internal">
        <lane id=":1_16_0" index="0" speed="3.65" length="3.23" shape="225.64,643.21 226.37,642.70 227.22,642.98 228.18,644.06"/>
    </edge>
    <edge id=":1_4" function="internal">
        <lane id=":1_4_0" index="0" speed="13.89" length="30.13" shape="234.38,614.70 231.92,622.57 229.78,631.06 228.39,638.71 228.18,644.06"/>
    </edge>
    <edge id=":1_5" function="internal">
        <lane id=":1_5_0" index="0" speed="13.89" length="32.30" shape="231.36,613.64 227.87,621.17 223.12,627.48 217.10,632.55 209.82,636.39"/>
    </edge>
    <edge id=":1_6" function="internal">
        <lane id=":1_6_0" index="0" speed="9.19" length="25.43" shape="231.36,613.64 227.84,620.77 223.58,624.15 218.59,623.81 212.87,619.72"/>
    </edge>
    <edge id=":1_7" function="internal">
        <lane id=":1_7_0" index="0" speed="3.65" length="1.44" shape="231.36,613.64 230.21,614.50"/>
    </edge>
    <edge id=":1_17" function="internal">
        <lane id=":1_17_0" index="0" speed="3.65" length="3.23" shape="230.21,614.50 229.32,614.62 228.70,613.97 228.34,612.58"/>
    </edge>
    <edge id=":1_8" function="internal">
        <lane id=":1_8_0" index="0" speed="7.14" length="14.79" shape="217.35,615.15 220.85,617.74 223.85,618.18 226.35,616.46 228.34,612.58"/>
    </edge>
    <edge id=":1_9" function="internal">
        <lane id=":1_9_0" index="0" speed="13.89" length="31.26" shape="217.35,615.15 221.96,621.92 225.18,630.37 227.20,638.43 228.18,644.06"/>
    </edge>
    <edge id=":1_10" function="internal">
        <lane id=":1_10_0" index="0" speed="9.26" length="25.42" shape="215.11,617.43 219.32,623.06 219.85,628.10 216.68,632.54 209.82,636.39"/>
    </edge>
    <edge id=":1_11" function="internal">
        <lane id=":1_11_0" index="0" speed="3.65" length="2.34" shape="215.11,617.43 215.41,618.84 215.13,619.70"/>
    </edge>
    <edge id=":1_18" function="internal">
        <lane id=":1_18_0" index="0" speed="3.65" length="2.34" shape="215.13,619.70 214.29,619.99 212.87,619.72"/>
    </edge>
    <edge id=":1_12" function="internal">
        <lane id=":1_12_0" index="0" speed="7.24" length="15.01" shape="208.61,633.42 212.36,631.23 213.95,628.60 213.37,625.53 210.63,622.01"/>
    </edge>
    <edge id=":1_13" function="internal">
        <lane id=":1_13_0" index="0" speed="13.89" length="29.59" shape="208.61,633.42 215.28,629.91 220.79,625.26 225.14,619.48 228.34,612.58"/>
    </edge>
    <edge id=":1_14" function="internal">
        <lane id=":1_14_0" index="0" speed="10.02" length="27.13" shape="208.61,633.42 216.23,631.48 222.03,632.61 226.02,636.80 228.18,644.06"/>
    </edge>
    <edge id=":1_15" function="internal">
        <lane id=":1_15_0" index="0" speed="3.65" length="1.44" shape="208.61,633.42 210.02,633.71"/>
    </edge>
    <edge id=":1_19" function="internal">
        <lane id=":1_19_0" index="0" speed="3.65" length="3.23" shape="210.02,633.71 210.70,634.30 210.63,635.19 209.82,636.39"/>
    </edge>
    <edge id=":1082_0" function="internal">
        <lane id=":1082_0_0" index="0" speed="3.65" length="4.67" shape="483.43,833.24 484.36,834.34 484.51,835.22 483.90,835.88 482.53,836.30"/>
    </edge>
    <edge id=":1084_0" function="internal">
        <lane id=":1084_0_0" index="0" speed="3.65" length="4.67" shape="331.44,907.19 330.22,907.94 329.32,907.97 328.76,907.28 328.54,905.85"/>
    </edge>
    <edge id=":113_0" function="internal">
        <lane id=":113_0_0" index="0" speed="7.85" length="15.22" shape="143.24,385.22 139.10,384.22 135.82,384.88 133.41,387.21 131.87,391.19"/>
    </edge>
    <edge id=":113_1" function="internal">
        <lane id=":113_1_0" index="0" speed="13.89" length="25.93" shape="143.24,385.22 118.97,376.47"/>
        <lane id=":113_1_1" index="1" speed="13.89" length="25.93" shape="144.43,382.25 119.91,373.41"/>
    </edge>
    <edge id=":113_3" function="internal">
        <lane id=":113_3_0" index="0" speed="3.65" length="1.44" shape="144.43,382.25 143.61,381.06"/>
    </edge>
    <edge id=":113_10" function="internal">
        <lane id=":113_10_0" index="0" speed="3.65" length="3.23" shape="143.61,381.06 143.54,380.17 144.20,379.58 145.62,379.28"/>
    </edge>
    <edge id=":113_4" function="internal">
        <lane id=":113_4_0" index="0" speed="13.89" length="26.33" shape="120.85,370.35 145.62,379.28"/>
    </edge>
    <edge id=":113_5" function="internal">
        <lane id=":113_5_0" index="0" speed="10.57" length="4.92" shape="120.85,370.35 125.19,372.66"/>
    </edge>
    <edge id=":113_6" function="internal">
        <lane id=":113_6_0" index="0" speed="3.65" length="1.44" shape="120.85,370.35 121.76,371.47"/>
    </edge>
    <edge id=":113_11" function="internal">
        <lane id=":113_11_0" index="0" speed="10.57" length="19.20" shape="125.19,372.66 125.73,372.95 128.67,377.17 129.68,383.01 128.76,390.47"/>
    </edge>
    <edge id=":113_12" function="internal">
        <lane id=":113_12_0" index="0" speed="3.65" length="3.23" shape="121.76,371.47 121.91,372.35 121.29,372.99 119.91,373.41"/>
    </edge>
    <edge id=":113_7" function="internal">
        <lane id=":113_7_0" index="0" speed="8.87" length="16.68" shape="125.64,389.76 126.12,384.99 125.17,381.18 122.79,378.34 118.97,376.47"/>
    </edge>
    <edge id=":113_8" function="internal">
        <lane id=":113_8_0" index="0" speed="10.24" length="26.75" shape="125.64,389.76 128.34,382.76 132.57,378.68 138.33,377.52 145.62,379.28"/>
    </edge>
    <edge id=":113_9" function="internal">
        <lane id=":113_9_0" index="0" speed="3.65" length="4.67" shape="125.64,389.76 126.68,388.77 127.55,388.55 128.24,389.12 128.76,390.47"/>
    </edge>
    <edge id=":16_0" function="internal">
        <lane id=":16_0_0" index="0" speed="9.29" length="13.06" shape="278.48,509.09 275.15,509.83 272.43,511.34 270.31,513.62 268.79,516.68"/>
        <lane id=":16_0_1" index="1" speed="10.46" length="16.72" shape="278.18,505.90 273.91,506.85 270.42,508.78 267.71,511.70 265.77,515.62"/>
    </edge>
    <edge id=":16_2" function="internal">
        <lane id=":16_2_0" index="0" speed="10.70" length="21.42" shape="278.18,505.90 272.84,505.60 268.40,503.58 264.86,499.85 262.22,494.41"/>
    </edge>
    <edge id=":16_3" function="internal">
        <lane id=":16_3_0" index="0" speed="3.65" length="4.67" shape="278.18,505.90 276.91,505.22 276.43,504.46 276.76,503.63 277.87,502.72"/>
    </edge>
    <edge id=":16_4" function="internal">
        <lane id=":16_4_0" index="0" speed="9.03" length="14.98" shape="265.24,493.36 266.94,496.41 269.56,498.46 273.10,499.50 277.57,499.53"/>
    </edge>
    <edge id=":16_5" function="internal">
        <lane id=":16_5_0" index="0" speed="13.89" length="23.41" shape="265.24,493.36 266.95,497.67 268.87,503.25 269.87,509.72 268.79,516.68"/>
        <lane id=":16_5_1" index="1" speed="13.89" length="23.41" shape="265.24,493.36 266.48,497.50 267.36,502.72 267.32,508.82 265.77,515.62"/>
    </edge>
    <edge id=":16_7" function="internal">
        <lane id=":16_7_0" index="0" speed="3.65" length="4.67" shape="265.24,493.36 264.88,494.75 264.25,495.39 263.37,495.28 262.22,494.41"/>
    </edge>
    <edge id=":16_8" function="internal">
        <lane id=":16_8_0" index="0" speed="13.89" length="20.36" shape="262.75,514.56 263.60,510.08 263.72,504.49 263.23,498.89 262.22,494.41"/>
    </edge>
    <edge id=":16_9" function="internal">
        <lane id=":16_9_0" index="0" speed="11.50" length="20.37" shape="262.75,514.56 265.11,509.79 268.42,506.22 272.68,503.87 277.87,502.72"/>
    </edge>
    <edge id=":16_10" function="internal">
        <lane id=":16_10_0" index="0" speed="3.65" length="4.67" shape="262.75,514.56 263.91,513.69 264.79,513.58 265.42,514.22 265.77,515.62"/>
    </edge>
    <edge id=":2_0" function="internal">
        <lane id=":2_0_0" index="0" speed="13.89" length="18.09" shape="237.83,711.59 235.62,708.50 233.04,705.29 230.66,701.21 229.09,695.48"/>
        <lane id=":2_0_1" index="1" speed="13.89" length="18.09" shape="237.83,711.59 236.11,708.37 234.60,704.91 233.31,700.65 232.26,695.02"/>
    </edge>
    <edge id=":2_2" function="internal">
        <lane id=":2_2_0" index="0" speed="13.89" length="16.39" shape="235.42,694.57 236.20,698.46 237.38,702.52 238.89,706.47 240.63,710.03"/>
    </edge>
    <edge id=":203_0" function="internal">
        <lane id=":203_0_0" index="0" speed="3.65" length="4.67" shape="37.55,552.42 36.17,552.82 35.30,552.61 34.94,551.79 35.11,550.36"/>
    </edge>
    <edge id=":210_0" function="internal">
        <lane id=":210_0_0" index="0" speed="13.89" length="21.62" shape="239.84,430.09 237.84,426.53 234.41,423.18 229.53,420.05 223.23,417.14"/>
    </edge>
    <edge id=":210_1" function="internal">
        <lane id=":210_1_0" index="0" speed="13.89" length="22.25" shape="239.84,430.09 238.21,423.97 237.75,418.33 238.47,413.17 240.35,408.49"/>
    </edge>
    <edge id=":210_2" function="internal">
        <lane id=":210_2_0" index="0" speed="3.65" length="1.44" shape="239.84,430.09 240.20,428.69"/>
    </edge>
    <edge id=":210_9" function="internal">
        <lane id=":210_9_0" index="0" speed="3.65" length="3.23" shape="240.20,428.69 240.82,428.05 241.71,428.17 242.86,429.04"/>
    </edge>
    <edge id=":210_3" function="internal">
        <lane id=":210_3_0" index="0" speed="13.78" length="19.55" shape="243.15,410.04 241.54,414.09 240.95,418.61 241.39,423.59 242.86,429.04"/>
    </edge>
    <edge id=":210_4" function="internal">
        <lane id=":210_4_0" index="0" speed="10.16" length="2.37" shape="243.15,410.04 241.64,411.87"/>
    </edge>
    <edge id=":210_5" function="internal">
        <lane id=":210_5_0" index="0" speed="3.65" length="1.32" shape="243.15,410.04 241.97,410.64"/>
    </edge>
    <edge id=":210_10" function="internal">
        <lane id=":210_10_0" index="0" speed="10.16" length="18.85" shape="241.64,411.87 240.00,413.86 235.83,415.82 230.63,415.92 224.41,414.17"/>
    </edge>
    <edge id=":210_11" function="internal">
        <lane id=":210_11_0" index="0" speed="3.65" length="3.36" shape="241.97,410.64 241.86,410.70 240.97,410.66 240.46,409.93 240.35,408.49"/>
    </edge>
    <edge id=":210_6" function="internal">
        <lane id=":210_6_0" index="0" speed="8.37" length="14.10" shape="225.60,411.19 229.29,412.10 232.51,411.70 235.26,409.97 237.55,406.94"/>
    </edge>
    <edge id=":210_7" function="internal">
        <lane id=":210_7_0" index="0" speed="13.89" length="25.61" shape="225.60,411.19 231.49,414.23 236.33,418.21 240.12,423.15 242.86,429.04"/>
    </edge>
    <edge id=":210_8" function="internal">
        <lane id=":210_8_0" index="0" speed="3.65" length="4.67" shape="225.60,411.19 226.42,412.38 226.49,413.27 225.82,413.87 224.41,414.17"/>
    </edge>
    <edge id=":225_0" function="internal">
        <lane id=":225_0_0" index="0" speed="9.46" length="14.72" shape="284.30,355.17 279.77,354.88 276.08,355.51 273.22,357.05 271.18,359.51"/>
    </edge>
    <edge id=":225_1" function="internal">
        <lane id=":225_1_0" index="0" speed="12.43" length="21.96" shape="284.30,355.17 278.82,353.67 274.31,350.96 270.75,347.05 268.16,341.94"/>
    </edge>
    <edge id=":225_2" function="internal">
        <lane id=":225_2_0" index="0" speed="3.65" length="1.44" shape="284.30,355.17 283.23,354.20"/>
    </edge>
    <edge id=":225_9" function="internal">
        <lane id=":225_9_0" index="0" speed="3.65" length="3.23" shape="283.23,354.20 282.95,353.35 283.47,352.62 284.78,352.01"/>
    </edge>
    <edge id=":225_3" function="internal">
        <lane id=":225_3_0" index="0" speed="10.97" length="16.96" shape="274.16,339.72 276.39,344.73 278.91,348.45 281.70,350.88 284.78,352.01"/>
    </edge>
    <edge id=":225_4" function="internal">
        <lane id=":225_4_0" index="0" speed="13.89" length="20.63" shape="274.16,339.72 275.17,344.20 275.02,348.99 273.69,354.10 271.18,359.51"/>
    </edge>
    <edge id=":225_5" function="internal">
        <lane id=":225_5_0" index="0" speed="3.65" length="1.44" shape="271.16,340.83 270.82,342.23"/>
    </edge>
    <edge id=":225_10" function="internal">
        <lane id=":225_10_0" index="0" speed="3.65" length="3.23" shape="270.82,342.23 270.21,342.88 269.32,342.79 268.16,341.94"/>
    </edge>
    <edge id=":225_6" function="internal">
        <lane id=":225_6_0" index="0" speed="11.97" length="15.13" shape="265.59,356.41 267.53,352.29 268.61,348.51 268.82,345.05 268.16,341.94"/>
    </edge>
    <edge id=":225_7" function="internal">
        <lane id=":225_7_0" index="0" speed="10.58" length="18.62" shape="268.39,357.96 271.03,354.67 274.64,352.58 279.22,351.70 284.78,352.01"/>
    </edge>
    <edge id=":225_8" function="internal">
        <lane id=":225_8_0" index="0" speed="3.65" length="1.44" shape="268.39,357.96 269.67,357.30"/>
    </edge>
    <edge id=":225_11" function="internal">
        <lane id=":225_11_0" index="0" speed="3.65" length="3.23" shape="269.67,357.30 270.56,357.33 271.07,358.07 271.18,359.51"/>
    </edge>
    <edge id=":237_0" function="internal">
        <lane id=":237_0_0" index="0" speed="13.89" length="25.69" shape="410.58,385.89 407.19,380.30 402.76,376.00 397.29,372.99 390.77,371.28"/>
    </edge>
    <edge id=":237_1" function="internal">
        <lane id=":237_1_0" index="0" speed="13.89" length="31.07" shape="410.58,385.89 408.19,380.74 404.94,373.09 402.02,364.42 400.62,356.20"/>
        <lane id=":237_1_1" index="1" speed="13.89" length="31.07" shape="410.58,385.89 408.69,380.72 406.54,373.04 404.72,364.33 403.82,356.09"/>
    </edge>
    <edge id=":237_3" function="internal">
        <lane id=":237_3_0" index="0" speed="10.27" length="8.66" shape="410.58,385.89 408.50,379.06 408.65,377.55"/>
    </edge>
    <edge id=":237_4" function="internal">
        <lane id=":237_4_0" index="0" speed="3.65" length="1.44" shape="410.58,385.89 410.81,384.46"/>
    </edge>
    <edge id=":237_18" function="internal">
        <lane id=":237_18_0" index="0" speed="10.27" length="16.46" shape="408.65,377.55 409.06,373.39 412.25,368.86 418.08,365.48"/>
    </edge>
    <edge id=":237_19" function="internal">
        <lane id=":237_19_0" index="0" speed="3.65" length="3.23" shape="410.81,384.46 411.37,383.77 412.26,383.80 413.49,384.55"/>
    </edge>
    <edge id=":237_5" function="internal">
        <lane id=":237_5_0" index="0" speed="8.55" length="17.08" shape="420.42,371.44 415.87,373.88 413.20,376.87 412.40,380.43 413.49,384.55"/>
    </edge>
    <edge id=":237_6" function="internal">
        <lane id=":237_6_0" index="0" speed="13.89" length="29.93" shape="420.42,371.44 412.55,373.06 403.96,373.01 396.18,372.14 390.77,371.28"/>
    </edge>
    <edge id=":237_7" function="internal">
        <lane id=":237_7_0" index="0" speed="9.34" length="6.99" shape="419.25,368.46 412.72,369.87 412.43,369.77"/>
    </edge>
    <edge id=":237_8" function="internal">
        <lane id=":237_8_0" index="0" speed="3.65" length="1.44" shape="419.25,368.46 417.84,368.16"/>
    </edge>
    <edge id=":237_20" function="internal">
        <lane id=":237_20_0" index="0" speed="9.34" length="17.85" shape="412.43,369.77 407.97,368.28 405.01,363.69 403.82,356.09"/>
    </edge>
    <edge id=":237_21" function="internal">
        <lane id=":237_21_0" index="0" speed="3.65" length="3.23" shape="417.84,368.16 417.17,367.56 417.25,366.67 418.08,365.48"/>
    </edge>
    <edge id=":237_9" function="internal">
        <lane id=":237_9_0" index="0" speed="7.36" length="14.92" shape="407.02,355.99 407.76,360.25 409.66,362.75 412.71,363.50 416.91,362.51"/>
    </edge>
    <edge id=":237_10" function="internal">
        <lane id=":237_10_0" index="0" speed="13.89" length="29.34" shape="407.02,355.99 407.81,361.92 409.53,370.44 411.62,378.88 413.49,384.55"/>
    </edge>
    <edge id=":237_11" function="internal">
        <lane id=":237_11_0" index="0" speed="10.13" length="3.37" shape="407.02,355.99 406.67,359.34"/>
    </edge>
    <edge id=":237_12" function="internal">
        <lane id=":237_12_0" index="0" speed="3.65" length="1.44" shape="407.02,355.99 406.26,357.22"/>
    </edge>
    <edge id=":237_22" function="internal">
        <lane id=":237_22_0" index="0" speed="10.13" length="23.30" shape="406.67,359.34 406.22,363.64 403.25,368.73 398.10,371.28 390.77,371.28"/>
    </edge>
    <edge id=":237_23" function="internal">
        <lane id=":237_23_0" index="0" speed="3.65" length="3.23" shape="406.26,357.22 405.47,357.64 404.66,357.27 403.82,356.09"/>
    </edge>
    <edge id=":237_13" function="internal">
        <lane id=":237_13_0" index="0" speed="8.40" length="17.94" shape="391.25,368.12 395.51,367.93 398.50,365.88 400.20,361.97 400.62,356.20"/>
    </edge>
    <edge id=":237_14" function="internal">
        <lane id=":237_14_0" index="0" speed="13.89" length="26.81" shape="391.25,368.12 396.04,368.07 402.44,366.96 409.67,365.03 416.91,362.51"/>
        <lane id=":237_14_1" index="1" speed="13.89" length="26.81" shape="391.25,368.12 396.22,368.54 403.03,368.45 410.66,367.54 418.08,365.48"/>
    </edge>
    <edge id=":237_16" function="internal">
        <lane id=":237_16_0" index="0" speed="13.89" length="6.57" shape="391.25,368.12 397.61,369.79"/>
    </edge>
    <edge id=":237_17" function="internal">
        <lane id=":237_17_0" index="0" speed="3.65" length="1.44" shape="391.25,368.12 392.32,369.09"/>
    </edge>
    <edge id=":237_24" function="internal">
        <lane id=":237_24_0" index="0" speed="13.89" length="22.29" shape="397.61,369.79 398.56,370.04 404.70,373.42 409.68,378.26 413.49,384.55"/>
    </edge>
    <edge id=":237_25" function="internal">
        <lane id=":237_25_0" index="0" speed="3.65" length="3.23" shape="392.32,369.09 392.59,369.94 392.08,370.67 390.77,371.28"/>
    </edge>
    <edge id=":243_0" function="internal">
        <lane id=":243_0_0" index="0" speed="13.89" length="32.77" shape="233.35,247.87 230.83,242.67 226.56,235.19 221.57,227.02 216.91,219.78"/>
        <lane id=":243_0_1" index="1" speed="13.89" length="32.77" shape="233.35,247.87 231.25,242.40 227.89,234.30 223.82,225.52 219.57,218.00"/>
    </edge>
    <edge id=":243_2" function="internal">
        <lane id=":243_2_0" index="0" speed="10.19" length="6.38" shape="233.35,247.87 231.75,241.70"/>
    </edge>
    <edge id=":243_3" function="internal">
        <lane id=":243_3_0" index="0" speed="3.65" length="1.44" shape="233.35,247.87 233.69,246.47"/>
    </edge>
    <edge id=":243_11" function="internal">
        <lane id=":243_11_0" index="0" speed="10.19" length="24.37" shape="231.75,241.70 231.02,238.91 231.53,231.71 235.47,226.99 243.46,225.52"/>
    </edge>
    <edge id=":243_12" function="internal">
        <lane id=":243_12_0" index="0" speed="3.65" length="3.23" shape="233.69,246.47 234.30,245.82 235.19,245.91 236.36,246.76"/>
    </edge>
    <edge id=":243_4" function="internal">
        <lane id=":243_4_0" index="0" speed="8.53" length="21.18" shape="243.33,228.72 239.19,229.63 237.14,232.75 237.20,238.09 239.36,245.65"/>
    </edge>
    <edge id=":243_5" function="internal">
        <lane id=":243_5_0" index="0" speed="13.89" length="27.04" shape="243.33,228.72 235.45,227.80 228.86,225.71 223.57,222.44 219.57,218.00"/>
    </edge>
    <edge id=":243_6" function="internal">
        <lane id=":243_6_0" index="0" speed="3.65" length="4.67" shape="243.33,228.72 242.16,227.87 241.80,227.06 242.23,226.28 243.46,225.52"/>
    </edge>
    <edge id=":243_7" function="internal">
        <lane id=":243_7_0" index="0" speed="13.18" length="21.01" shape="224.90,214.45 227.90,217.70 232.01,220.09 237.24,221.63 243.58,222.32"/>
    </edge>
    <edge id=":243_8" function="internal">
        <lane id=":243_8_0" index="0" speed="13.89" length="34.08" shape="224.90,214.45 229.01,221.52 232.90,229.66 236.41,237.99 239.36,245.65"/>
        <lane id=":243_8_1" index="1" speed="13.89" length="34.08" shape="222.23,216.23 226.29,223.19 230.07,231.10 233.47,239.20 236.36,246.76"/>
    </edge>
    <edge id=":243_10" function="internal">
        <lane id=":243_10_0" index="0" speed="3.65" length="1.44" shape="222.23,216.23 222.23,217.67"/>
    </edge>
    <edge id=":243_13" function="internal">
        <lane id=":243_13_0" index="0" speed="3.65" length="3.23" shape="222.23,217.67 221.79,218.45 220.90,218.56 219.57,218.00"/>
    </edge>
    <edge id=":253_0" function="internal">
        <lane id=":253_0_0" index="0" speed="11.89" length="20.44" shape="467.05,481.03 462.26,483.30 458.57,486.52 455.99,490.69 454.51,495.81"/>
    </edge>
    <edge id=":253_1" function="internal">
        <lane id=":253_1_0" index="0" speed="13.89" length="24.64" shape="467.05,481.03 460.67,483.05 455.13,484.53 449.52,485.74 442.93,486.97"/>
        <lane id=":253_1_1" index="1" speed="13.89" length="24.64" shape="466.03,477.99 459.72,480.00 454.33,481.44 448.88,482.61 442.36,483.82"/>
    </edge>
    <edge id=":253_3" function="internal">
        <lane id=":253_3_0" index="0" speed="10.70" length="4.04" shape="466.03,477.99 462.03,478.52"/>
    </edge>
    <edge id=":253_4" function="internal">
        <lane id=":253_4_0" index="0" speed="3.65" length="1.44" shape="466.03,477.99 464.64,477.62"/>
    </edge>
    <edge id=":253_18" function="internal">
        <lane id=":253_18_0" index="0" speed="10.70" length="20.01" shape="462.03,478.52 460.63,478.70 455.76,477.02 451.43,472.94 447.64,466.47"/>
    </edge>
    <edge id=":253_19" function="internal">
        <lane id=":253_19_0" index="0" speed="3.65" length="3.23" shape="464.64,477.62 464.01,476.99 464.13,476.10 465.01,474.96"/>
    </edge>
    <edge id=":253_5" function="internal">
        <lane id=":253_5_0" index="0" speed="9.01" length="16.79" shape="450.54,465.13 453.07,469.23 456.16,471.73 459.80,472.63 463.99,471.93"/>
    </edge>
    <edge id=":253_6" function="internal">
        <lane id=":253_6_0" index="0" speed="13.89" length="31.05" shape="450.54,465.13 452.16,471.15 453.62,480.33 454.53,489.57 454.51,495.81"/>
    </edge>
    <edge id=":253_7" function="internal">
        <lane id=":253_7_0" index="0" speed="9.59" length="10.96" shape="450.54,465.13 452.77,472.27 452.38,475.73"/>
    </edge>
    <edge id=":253_8" function="internal">
        <lane id=":253_8_0" index="0" speed="3.65" length="1.44" shape="450.54,465.13 450.32,466.56"/>
    </edge>
    <edge id=":253_20" function="internal">
        <lane id=":253_20_0" index="0" speed="9.59" length="13.92" shape="452.38,475.73 452.15,477.76 448.68,481.61 442.36,483.82"/>
    </edge>
    <edge id=":253_21" function="internal">
        <lane id=":253_21_0" index="0" speed="3.65" length="3.23" shape="450.32,466.56 449.76,467.26 448.86,467.23 447.64,466.47"/>
    </edge>
    <edge id=":253_9" function="internal">
        <lane id=":253_9_0" index="0" speed="7.70" length="15.59" shape="441.23,477.52 445.61,476.12 448.14,473.81 448.81,470.59 447.64,466.47"/>
    </edge>
    <edge id=":253_10" function="internal">
        <lane id=":253_10_0" index="0" speed="13.89" length="23.71" shape="441.23,477.52 447.61,476.35 452.75,475.26 457.82,473.90 463.99,471.93"/>
        <lane id=":253_10_1" index="1" speed="13.89" length="23.71" shape="441.80,480.67 448.24,479.48 453.54,478.35 458.77,476.95 465.01,474.96"/>
    </edge>
    <edge id=":253_12" function="internal">
        <lane id=":253_12_0" index="0" speed="9.34" length="4.29" shape="441.80,480.67 446.09,480.60"/>
    </edge>
    <edge id=":253_13" function="internal">
        <lane id=":253_13_0" index="0" speed="3.65" length="1.44" shape="441.80,480.67 443.12,481.25"/>
    </edge>
    <edge id=":253_22" function="internal">
        <lane id=":253_22_0" index="0" speed="9.34" length="20.55" shape="446.09,480.60 448.48,480.56 452.82,483.05 454.83,488.13 454.51,495.81"/>
    </edge>
    <edge id=":253_23" function="internal">
        <lane id=":253_23_0" index="0" speed="3.65" length="3.23" shape="443.12,481.25 443.65,481.96 443.40,482.82 442.36,483.82"/>
    </edge>
    <edge id=":253_14" function="internal">
        <lane id=":253_14_0" index="0" speed="7.35" length="14.92" shape="451.35,495.29 451.46,490.97 450.09,488.14 447.24,486.81 442.93,486.97"/>
    </edge>
    <edge id=":253_15" function="internal">
        <lane id=":253_15_0" index="0" speed="13.89" length="29.18" shape="451.35,495.29 451.41,489.34 450.58,480.73 449.21,472.20 447.64,466.47"/>
    </edge>
    <edge id=":253_16" function="internal">
        <lane id=":253_16_0" index="0" speed="13.30" length="2.84" shape="451.35,495.29 452.05,492.53"/>
    </edge>
    <edge id=":253_17" function="internal">
        <lane id=":253_17_0" index="0" speed="3.65" length="1.29" shape="451.35,495.29 452.23,494.35"/>
    </edge>
    <edge id=":253_24" function="internal">
        <lane id=":253_24_0" index="0" speed="13.30" length="22.88" shape="452.05,492.53 453.24,487.77 456.15,481.87 460.07,477.60 465.01,474.96"/>
    </edge>
    <edge id=":253_25" function="internal">
        <lane id=":253_25_0" index="0" speed="3.65" length="3.39" shape="452.23,494.35 452.34,494.23 453.19,493.97 453.92,494.50 454.51,495.81"/>
    </edge>
    <edge id=":275_0" function="internal">
        <lane id=":275_0_0" index="0" speed="8.34" length="15.38" shape="490.00,354.39 487.89,350.75 485.12,348.65 481.69,348.08 477.59,349.04"/>
    </edge>
    <edge id=":275_1" function="internal">
        <lane id=":275_1_0" index="0" speed="13.89" length="27.85" shape="492.97,353.20 490.92,346.30 490.37,339.50 491.33,332.79 493.79,326.18"/>
    </edge>
    <edge id=":275_2" function="internal">
        <lane id=":275_2_0" index="0" speed="3.65" length="2.34" shape="492.97,353.20 493.26,351.79 493.85,351.12"/>
    </edge>
    <edge id=":275_10" function="internal">
        <lane id=":275_10_0" index="0" speed="3.65" length="2.34" shape="493.85,351.12 494.74,351.19 495.93,352.00"/>
    </edge>
    <edge id=":275_3" function="internal">
        <lane id=":275_3_0" index="0" speed="13.89" length="22.49" shape="499.54,328.99 497.56,334.32 496.80,339.73 497.24,345.22 498.90,350.81"/>
    </edge>
    <edge id=":275_4" function="internal">
        <lane id=":275_4_0" index="0" speed="13.89" length="29.21" shape="499.54,328.99 495.56,335.40 490.41,341.02 484.33,345.63 477.59,349.04"/>
        <lane id=":275_4_1" index="1" speed="13.89" length="29.21" shape="496.66,327.58 492.96,333.75 488.39,338.82 482.90,342.90 476.42,346.06"/>
    </edge>
    <edge id=":275_6" function="internal">
        <lane id=":275_6_0" index="0" speed="3.65" length="1.44" shape="496.66,327.58 495.42,328.31"/>
    </edge>
    <edge id=":275_11" function="internal">
        <lane id=":275_11_0" index="0" speed="3.65" length="3.23" shape="495.42,328.31 494.52,328.32 493.98,327.61 493.79,326.18"/>
    </edge>
    <edge id=":275_7" function="internal">
        <lane id=":275_7_0" index="0" speed="13.89" length="24.49" shape="474.09,340.10 480.79,337.02 486.61,333.46 491.09,329.74 493.79,326.18"/>
    </edge>
    <edge id=":275_8" function="internal">
        <lane id=":275_8_0" index="0" speed="10.62" length="3.22" shape="475.26,343.08 478.39,342.34"/>
    </edge>
    <edge id=":275_9" function="internal">
        <lane id=":275_9_0" index="0" speed="3.65" length="1.44" shape="475.26,343.08 476.67,343.39"/>
    </edge>
    <edge id=":275_12" function="internal">
        <lane id=":275_12_0" index="0" speed="10.62" length="22.40" shape="478.39,342.34 482.08,341.47 487.80,342.42 492.42,345.93 495.93,352.00"/>
    </edge>
    <edge id=":275_13" function="internal">
        <lane id=":275_13_0" index="0" speed="3.65" length="3.23" shape="476.67,343.39 477.33,343.99 477.25,344.88 476.42,346.06"/>
    </edge>
    <edge id=":285_0" function="internal">
        <lane id=":285_0_0" index="0" speed="3.65" length="4.67" shape="400.90,266.25 401.66,265.03 402.45,264.60 403.26,264.97 404.10,266.15"/>
    </edge>
    <edge id=":287_0" function="internal">
        <lane id=":287_0_0" index="0" speed="13.89" length="23.72" shape="374.64,237.31 369.70,235.98 363.10,234.59 356.44,233.46 351.36,232.92"/>
    </edge>
    <edge id=":287_1" function="internal">
        <lane id=":287_1_0" index="0" speed="9.62" length="3.78" shape="374.64,237.31 371.31,235.51"/>
    </edge>
    <edge id=":287_2" function="internal">
        <lane id=":287_2_0" index="0" speed="3.65" length="1.44" shape="374.64,237.31 373.76,236.17"/>
    </edge>
    <edge id=":287_10" function="internal">
        <lane id=":287_10_0" index="0" speed="9.62" length="20.30" shape="371.31,235.51 369.17,234.35 366.49,230.12 366.58,224.62 369.44,217.84"/>
    </edge>
    <edge id=":287_11" function="internal">
        <lane id=":287_11_0" index="0" speed="3.65" length="3.23" shape="373.76,236.17 373.63,235.28 374.27,234.65 375.66,234.28"/>
    </edge>
    <edge id=":287_3" function="internal">
        <lane id=":287_3_0" index="0" speed="7.74" length="15.15" shape="372.22,219.43 370.64,223.41 370.86,226.70 372.88,229.31 376.69,231.25"/>
    </edge>
    <edge id=":287_4" function="internal">
        <lane id=":287_4_0" index="0" speed="13.36" length="26.16" shape="372.22,219.43 367.91,225.52 362.99,229.80 357.48,232.26 351.36,232.92"/>
    </edge>
    <edge id=":287_5" function="internal">
        <lane id=":287_5_0" index="0" speed="3.65" length="4.67" shape="372.22,219.43 370.92,220.07 370.03,220.02 369.54,219.28 369.44,217.84"/>
    </edge>
    <edge id=":287_6" function="internal">
        <lane id=":287_6_0" index="0" speed="11.49" length="19.18" shape="351.61,226.52 355.91,226.01 359.85,224.13 363.44,220.87 366.66,216.25"/>
    </edge>
    <edge id=":287_7" function="internal">
        <lane id=":287_7_0" index="0" speed="13.89" length="25.17" shape="351.61,226.52 358.41,226.97 364.34,227.83 370.18,229.21 376.69,231.25"/>
        <lane id=":287_7_1" index="1" speed="13.89" length="25.17" shape="351.49,229.72 358.15,230.15 363.77,230.94 369.29,232.27 375.66,234.28"/>
    </edge>
    <edge id=":287_9" function="internal">
        <lane id=":287_9_0" index="0" speed="3.65" length="1.44" shape="351.49,229.72 352.65,230.57"/>
    </edge>
    <edge id=":287_12" function="internal">
        <lane id=":287_12_0" index="0" speed="3.65" length="3.23" shape="352.65,230.57 353.02,231.38 352.59,232.16 351.36,232.92"/>
    </edge>
    <edge id=":293_0" function="internal">
        <lane id=":293_0_0" index="0" speed="8.39" length="16.00" shape="175.99,158.38 172.99,154.97 169.72,153.32 166.19,153.44 162.37,155.32"/>
    </edge>
    <edge id=":293_1" function="internal">
        <lane id=":293_1_0" index="0" speed="9.78" length="23.79" shape="178.65,156.61 176.23,151.10 176.62,146.10 179.85,141.62 185.90,137.65"/>
    </edge>
    <edge id=":293_2" function="internal">
        <lane id=":293_2_0" index="0" speed="3.65" length="4.67" shape="178.65,156.61 178.65,155.16 179.10,154.39 179.99,154.28 181.32,154.83"/>
    </edge>
    <edge id=":293_3" function="internal">
        <lane id=":293_3_0" index="0" speed="7.93" length="15.27" shape="187.33,140.52 183.82,142.94 182.09,145.84 182.15,149.21 183.98,153.06"/>
    </edge>
    <edge id=":293_4" function="internal">
        <lane id=":293_4_0" index="0" speed="13.89" length="29.02" shape="187.33,140.52 182.11,143.37 174.71,147.68 167.37,152.11 162.37,155.32"/>
    </edge>
    <edge id=":293_5" function="internal">
        <lane id=":293_5_0" index="0" speed="3.65" length="4.67" shape="187.33,140.52 185.90,140.33 185.18,139.80 185.18,138.90 185.90,137.65"/>
    </edge>
    <edge id=":293_6" function="internal">
        <lane id=":293_6_0" index="0" speed="13.89" length="29.73" shape="160.54,152.70 164.75,149.32 170.68,144.34 177.53,139.06 184.48,134.79"/>
        <lane id=":293_6_1" index="1" speed="13.89" length="29.73" shape="160.54,152.70 164.97,149.77 171.40,145.77 178.74,141.48 185.90,137.65"/>
    </edge>
    <edge id=":293_8" function="internal">
        <lane id=":293_8_0" index="0" speed="10.15" length="23.90" shape="160.54,152.70 166.78,149.37 172.33,148.61 177.17,150.43 181.32,154.83"/>
    </edge>
    <edge id=":293_9" function="internal">
        <lane id=":293_9_0" index="0" speed="3.65" length="4.67" shape="160.54,152.70 161.98,152.67 162.77,153.09 162.90,153.98 162.37,155.32"/>
    </edge>
    <edge id=":4_0" function="internal">
        <lane id=":4_0_0" index="0" speed="3.65" length="4.67" shape="139.47,665.05 138.06,664.76 137.39,664.17 137.46,663.28 138.27,662.09"/>
    </edge>
    <edge id=":403_0" function="internal">
        <lane id=":403_0_0" index="0" speed="10.56" length="15.17" shape="445.49,550.14 444.38,555.03 442.86,558.80 440.92,561.45 438.58,562.99"/>
        <lane id=":403_0_1" index="1" speed="9.93" length="13.36" shape="445.49,550.14 444.54,553.47 442.88,556.22 440.51,558.40 437.44,560.00"/>
    </edge>
    <edge id=":403_2" function="internal">
        <lane id=":403_2_0" index="0" speed="8.67" length="10.02" shape="436.29,557.01 438.60,555.81 440.37,554.18 441.62,552.11 442.33,549.61"/>
    </edge>
    <edge id=":409_0" function="internal">
        <lane id=":409_0_0" index="0" speed="8.95" length="18.84" shape="536.88,445.06 538.11,450.12 537.39,454.27 534.70,457.52 530.05,459.86"/>
        <lane id=":409_0_1" index="1" speed="7.65" length="13.46" shape="533.91,446.26 534.79,449.87 534.27,452.83 532.36,455.15 529.03,456.83"/>
    </edge>
    <edge id=":409_2" function="internal">
        <lane id=":409_2_0" index="0" speed="3.90" length="2.69" shape="527.00,450.76 527.66,450.43 528.04,449.96 528.15,449.37 527.97,448.65"/>
        <lane id=":409_2_1" index="1" speed="6.07" length="8.08" shape="528.02,453.80 530.01,452.79 531.16,451.40 531.47,449.62 530.94,447.45"/>
    </edge>
    <edge id=":439_0" function="internal">
        <lane id=":439_0_0" index="0" speed="10.19" length="18.06" shape="376.08,498.97 372.03,500.39 368.93,503.04 366.76,506.92 365.52,512.02"/>
    </edge>
    <edge id=":439_1" function="internal">
        <lane id=":439_1_0" index="0" speed="13.89" length="25.61" shape="376.08,498.97 350.54,502.20"/>
        <lane id=":439_1_1" index="1" speed="13.89" length="25.61" shape="375.51,495.82 350.23,499.01"/>
    </edge>
    <edge id=":439_3" function="internal">
        <lane id=":439_3_0" index="0" speed="3.65" length="1.44" shape="375.51,495.82 374.19,495.25"/>
    </edge>
    <edge id=":439_11" function="internal">
        <lane id=":439_11_0" index="0" speed="3.65" length="3.23" shape="374.19,495.25 373.65,494.53 373.91,493.67 374.95,492.67"/>
    </edge>
    <edge id=":439_4" function="internal">
        <lane id=":439_4_0" index="0" speed="13.89" length="25.08" shape="349.63,492.64 374.38,489.52"/>
        <lane id=":439_4_1" index="1" speed="13.89" length="25.08" shape="349.93,495.83 374.95,492.67"/>
    </edge>
    <edge id=":439_6" function="internal">
        <lane id=":439_6_0" index="0" speed="10.09" length="4.14" shape="349.93,495.83 354.06,496.02"/>
    </edge>
    <edge id=":439_7" function="internal">
        <lane id=":439_7_0" index="0" speed="3.65" length="1.44" shape="349.93,495.83 351.20,496.51"/>
    </edge>
    <edge id=":439_12" function="internal">
        <lane id=":439_12_0" index="0" speed="10.09" length="23.11" shape="354.06,496.02 357.65,496.19 362.82,499.01 365.45,504.29 365.52,512.02"/>
    </edge>
    <edge id=":439_13" function="internal">
        <lane id=":439_13_0" index="0" speed="3.65" length="3.23" shape="351.20,496.51 351.67,497.27 351.35,498.10 350.23,499.01"/>
    </edge>
    <edge id=":439_8" function="internal">
        <lane id=":439_8_0" index="0" speed="7.64" length="15.10" shape="359.18,511.17 359.14,506.89 357.68,503.96 354.82,502.40 350.54,502.20"/>
    </edge>
    <edge id=":439_9" function="internal">
        <lane id=":439_9_0" index="0" speed="11.76" length="24.30" shape="362.35,511.60 364.00,504.01 366.64,498.33 370.29,494.55 374.95,492.67"/>
    </edge>
    <edge id=":439_10" function="internal">
        <lane id=":439_10_0" index="0" speed="3.65" length="1.44" shape="362.35,511.60 363.30,510.51"/>
    </edge>
    <edge id=":439_14" function="internal">
        <lane id=":439_14_0" index="0" speed="3.65" length="3.23" shape="363.30,510.51 364.15,510.22 364.89,510.73 365.52,512.02"/>
    </edge>
    <edge id=":443_0" function="internal">
        <lane id=":443_0_0" index="0" speed="13.89" length="23.06" shape="426.41,141.42 420.33,145.17 415.22,148.88 411.28,152.47 408.67,155.86"/>
    </edge>
    <edge id=":443_1" function="internal">
        <lane id=":443_1_0" index="0" speed="11.77" length="3.57" shape="424.81,138.65 421.50,139.99"/>
    </edge>
    <edge id=":443_2" function="internal">
        <lane id=":443_2_0" index="0" speed="3.65" length="1.44" shape="424.81,138.65 423.37,138.55"/>
    </edge>
    <edge id=":443_11" function="internal">
        <lane id=":443_11_0" index="0" speed="11.77" length="19.18" shape="421.50,139.99 419.49,140.81 414.18,141.15 408.90,139.68 403.63,136.40"/>
    </edge>
    <edge id=":443_12" function="internal">
        <lane id=":443_12_0" index="0" speed="3.65" length="3.23" shape="423.37,138.55 422.63,138.06 422.58,137.16 423.22,135.87"/>
    </edge>
    <edge id=":443_3" function="internal">
        <lane id=":443_3_0" index="0" speed="9.65" length="15.07" shape="407.62,131.39 411.16,133.63 414.68,134.65 418.16,134.48 421.63,133.10"/>
        <lane id=":443_3_1" index="1" speed="10.76" length="18.91" shape="405.63,133.90 410.03,136.65 414.43,137.90 418.83,137.64 423.22,135.87"/>
    </edge>
    <edge id=":443_5" function="internal">
        <lane id=":443_5_0" index="0" speed="11.00" length="24.50" shape="405.63,133.90 409.84,138.48 411.76,143.67 411.37,149.46 408.67,155.86"/>
    </edge>
    <edge id=":443_6" function="internal">
        <lane id=":443_6_0" index="0" speed="3.65" length="2.34" shape="405.63,133.90 406.07,135.27 405.88,136.14"/>
    </edge>
    <edge id=":443_13" function="internal">
        <lane id=":443_13_0" index="0" speed="3.65" length="2.34" shape="405.88,136.14 405.07,136.52 403.63,136.40"/>
    </edge>
    <edge id=":443_7" function="internal">
        <lane id=":443_7_0" index="0" speed="8.78" length="15.29" shape="403.12,152.67 404.89,148.57 405.23,144.91 404.14,141.69 401.64,138.90"/>
    </edge>
    <edge id=":443_8" function="internal">
        <lane id=":443_8_0" index="0" speed="13.89" length="26.45" shape="403.12,152.67 406.89,146.66 410.99,141.50 415.78,137.04 421.63,133.10"/>
        <lane id=":443_8_1" index="1" speed="13.89" length="26.45" shape="405.90,154.27 409.48,148.43 413.17,143.68 417.56,139.63 423.22,135.87"/>
    </edge>
    <edge id=":443_10" function="internal">
        <lane id=":443_10_0" index="0" speed="3.65" length="1.44" shape="405.90,154.27 407.19,153.62"/>
    </edge>
    <edge id=":443_14" function="internal">
        <lane id=":443_14_0" index="0" speed="3.65" length="3.23" shape="407.19,153.62 408.08,153.67 408.58,154.42 408.67,155.86"/>
    </edge>
    <edge id=":463_0" function="internal">
        <lane id=":463_0_0" index="0" speed="3.65" length="4.67" shape="479.73,269.51 480.61,270.66 480.74,271.54 480.10,272.17 478.71,272.55"/>
    </edge>
    <edge id=":570_0" function="internal">
        <lane id=":570_0_0" index="0" speed="13.89" length="27.91" shape="-0.52,351.08 -0.24,345.31 0.87,337.16 2.49,329.13 4.30,323.70"/>
    </edge>
    <edge id=":570_1" function="internal">
        <lane id=":570_1_0" index="0" speed="9.30" length="24.97" shape="-0.52,351.08 -0.09,343.34 2.43,338.50 7.03,336.54 13.73,337.47"/>
    </edge>
    <edge id=":570_2" function="internal">
        <lane id=":570_2_0" index="0" speed="3.65" length="4.67" shape="-0.52,351.08 0.20,349.82 0.97,349.37 1.80,349.72 2.68,350.86"/>
    </edge>
    <edge id=":570_3" function="internal">
        <lane id=":570_3_0" index="0" speed="7.30" length="14.89" shape="11.85,343.59 7.58,342.91 4.62,343.89 2.99,346.54 2.68,350.86"/>
    </edge>
    <edge id=":570_4" function="internal">
        <lane id=":570_4_0" index="0" speed="9.87" length="25.56" shape="11.85,343.59 5.47,340.53 2.09,336.20 1.70,330.59 4.30,323.70"/>
    </edge>
    <edge id=":570_5" function="internal">
        <lane id=":570_5_0" index="0" speed="3.65" length="4.67" shape="12.79,340.53 11.88,339.41 11.73,338.53 12.35,337.88 13.73,337.47"/>
    </edge>
    <edge id=":570_6" function="internal">
        <lane id=":570_6_0" index="0" speed="8.07" length="16.66" shape="7.11,325.23 5.74,329.28 6.38,332.66 9.05,335.40 13.73,337.47"/>
    </edge>
    <edge id=":570_7" function="internal">
        <lane id=":570_7_0" index="0" speed="13.89" length="26.13" shape="7.11,325.23 5.36,330.39 3.87,337.82 2.89,345.37 2.68,350.86"/>
    </edge>
    <edge id=":570_8" function="internal">
        <lane id=":570_8_0" index="0" speed="3.65" length="4.67" shape="7.11,325.23 5.83,325.90 4.94,325.87 4.43,325.14 4.30,323.70"/>
    </edge>
    <edge id=":576_0" function="internal">
        <lane id=":576_0_0" index="0" speed="11.62" length="13.09" shape="298.51,806.20 295.37,806.58 292.41,807.63 289.64,809.35 287.04,811.73"/>
    </edge>
    <edge id=":576_1" function="internal">
        <lane id=":576_1_0" index="0" speed="11.36" length="2.64" shape="298.51,806.20 295.91,805.79"/>
    </edge>
    <edge id=":576_2" function="internal">
        <lane id=":576_2_0" index="0" speed="3.65" length="1.33" shape="298.51,806.20 297.40,805.48"/>
    </edge>
    <edge id=":576_9" function="internal">
        <lane id=":576_9_0" index="0" speed="11.36" length="15.87" shape="295.91,805.79 294.59,805.58 290.94,803.60 287.56,800.27 284.45,795.58"/>
    </edge>
    <edge id=":576_10" function="internal">
        <lane id=":576_10_0" index="0" speed="3.65" length="3.34" shape="297.40,805.48 297.30,805.42 296.89,804.62 297.28,803.82 298.47,803.00"/>
    </edge>
    <edge id=":576_3" function="internal">
        <lane id=":576_3_0" index="0" speed="9.68" length="13.25" shape="287.24,794.02 289.17,796.59 291.67,798.41 294.76,799.48 298.43,799.80"/>
    </edge>
    <edge id=":576_4" function="internal">
        <lane id=":576_4_0" index="0" speed="10.49" length="19.01" shape="287.24,794.02 289.50,799.22 290.22,803.91 289.40,808.08 287.04,811.73"/>
    </edge>
    <edge id=":576_5" function="internal">
        <lane id=":576_5_0" index="0" speed="3.65" length="4.67" shape="287.24,794.02 287.13,795.46 286.62,796.20 285.73,796.24 284.45,795.58"/>
    </edge>
    <edge id=":576_6" function="internal">
        <lane id=":576_6_0" index="0" speed="9.37" length="14.99" shape="284.69,809.57 286.43,806.78 286.97,803.52 286.31,799.79 284.45,795.58"/>
    </edge>
    <edge id=":576_7" function="internal">
        <lane id=":576_7_0" index="0" speed="12.69" length="15.70" shape="284.69,809.57 287.78,806.73 291.10,804.70 294.67,803.45 298.47,803.00"/>
    </edge>
    <edge id=":576_8" function="internal">
        <lane id=":576_8_0" index="0" speed="3.65" length="1.44" shape="284.69,809.57 286.09,809.23"/>
    </edge>
    <edge id=":576_11" function="internal">
        <lane id=":576_11_0" index="0" speed="3.65" length="3.23" shape="286.09,809.23 286.95,809.47 287.27,810.31 287.04,811.73"/>
    </edge>
    <edge id=":590_0" function="internal">
        <lane id=":590_0_0" index="0" speed="11.69" length="20.65" shape="367.61,590.13 361.87,592.87 357.66,596.11 354.98,599.84 353.84,604.08"/>
    </edge>
    <edge id=":590_1" function="internal">
        <lane id=":590_1_0" index="0" speed="8.47" length="22.14" shape="366.46,587.14 360.03,588.66 355.74,587.47 353.59,583.56 353.58,576.95"/>
    </edge>
    <edge id=":590_2" function="internal">
        <lane id=":590_2_0" index="0" speed="3.65" length="1.44" shape="366.46,587.14 365.06,586.82"/>
    </edge>
    <edge id=":590_10" function="internal">
        <lane id=":590_10_0" index="0" speed="3.65" length="3.23" shape="365.06,586.82 364.40,586.22 364.49,585.33 365.32,584.15"/>
    </edge>
    <edge id=":590_3" function="internal">
        <lane id=":590_3_0" index="0" speed="7.01" length="14.72" shape="356.76,577.38 356.76,581.77 358.19,584.37 361.04,585.16 365.32,584.15"/>
    </edge>
    <edge id=":590_4" function="internal">
        <lane id=":590_4_0" index="0" speed="13.89" length="26.86" shape="356.76,577.38 353.84,604.08"/>
    </edge>
    <edge id=":590_5" function="internal">
        <lane id=":590_5_0" index="0" speed="3.65" length="1.44" shape="356.76,577.38 355.80,578.46"/>
    </edge>
    <edge id=":590_11" function="internal">
        <lane id=":590_11_0" index="0" speed="3.65" length="3.23" shape="355.80,578.46 354.96,578.75 354.22,578.25 353.58,576.95"/>
    </edge>
    <edge id=":590_6" function="internal">
        <lane id=":590_6_0" index="0" speed="13.89" length="27.10" shape="347.46,603.54 350.41,576.52"/>
        <lane id=":590_6_1" index="1" speed="13.89" length="27.10" shape="350.65,603.81 353.58,576.95"/>
    </edge>
    <edge id=":590_8" function="internal">
        <lane id=":590_8_0" index="0" speed="13.06" length="6.81" shape="350.65,603.81 352.03,597.14"/>
    </edge>
    <edge id=":590_9" function="internal">
        <lane id=":590_9_0" index="0" speed="3.65" length="1.44" shape="350.65,603.81 351.55,602.68"/>
    </edge>
    <edge id=":590_12" function="internal">
        <lane id=":590_12_0" index="0" speed="13.06" length="19.16" shape="352.03,597.14 354.93,591.64 359.36,587.31 365.32,584.15"/>
    </edge>
    <edge id=":590_13" function="internal">
        <lane id=":590_13_0" index="0" speed="3.65" length="3.23" shape="351.55,602.68 352.38,602.35 353.14,602.82 353.84,604.08"/>
    </edge>
    <edge id=":601_0" function="internal">
        <lane id=":601_0_0" index="0" speed="7.12" length="14.78" shape="552.67,241.94 549.52,238.91 546.60,238.11 543.93,239.52 541.50,243.14"/>
    </edge>
    <edge id=":601_1" function="internal">
        <lane id=":601_1_0" index="0" speed="12.65" length="25.76" shape="552.67,241.94 548.20,235.26 545.78,229.09 545.40,223.42 547.08,218.27"/>
    </edge>
    <edge id=":601_2" function="internal">
        <lane id=":601_2_0" index="0" speed="3.65" length="4.67" shape="552.67,241.94 552.55,240.50 552.93,239.69 553.80,239.51 555.18,239.95"/>
    </edge>
    <edge id=":601_3" function="internal">
        <lane id=":601_3_0" index="0" speed="11.72" length="22.01" shape="549.88,219.81 548.57,224.05 549.02,228.81 551.22,234.12 555.18,239.95"/>
    </edge>
    <edge id=":601_4" function="internal">
        <lane id=":601_4_0" index="0" speed="13.89" length="24.65" shape="549.88,219.81 538.62,241.74"/>
    </edge>
    <edge id=":601_5" function="internal">
        <lane id=":601_5_0" index="0" speed="3.65" length="1.44" shape="549.88,219.81 548.60,220.47"/>
    </edge>
    <edge id=":601_10" function="internal">
        <lane id=":601_10_0" index="0" speed="3.65" length="3.23" shape="548.60,220.47 547.71,220.44 547.20,219.70 547.08,218.27"/>
    </edge>
    <edge id=":601_6" function="internal">
        <lane id=":601_6_0" index="0" speed="13.89" length="24.97" shape="535.75,240.33 537.33,235.98 539.03,230.13 541.22,223.48 544.27,216.72"/>
        <lane id=":601_6_1" index="1" speed="13.89" length="24.97" shape="535.75,240.33 547.08,218.27"/>
    </edge>
    <edge id=":601_8" function="internal">
        <lane id=":601_8_0" index="0" speed="9.18" length="5.30" shape="535.75,240.33 538.78,235.98"/>
    </edge>
    <edge id=":601_9" function="internal">
        <lane id=":601_9_0" index="0" speed="3.65" length="1.44" shape="535.75,240.33 536.99,239.61"/>
    </edge>
    <edge id=":601_11" function="internal">
        <lane id=":601_11_0" index="0" speed="9.18" length="20.19" shape="538.78,235.98 539.79,234.53 544.37,232.53 549.50,234.34 555.18,239.95"/>
    </edge>
    <edge id=":601_12" function="internal">
        <lane id=":601_12_0" index="0" speed="3.65" length="3.23" shape="536.99,239.61 537.89,239.60 538.43,240.31 538.62,241.74"/>
    </edge>
    <edge id=":70_0" function="internal">
        <lane id=":70_0_0" index="0" speed="13.89" length="19.82" shape="156.22,568.77 152.24,563.78 150.14,559.11 148.96,554.86 147.76,551.15"/>
    </edge>
    <edge id=":70_1" function="internal">
        <lane id=":70_1_0" index="0" speed="13.89" length="17.09" shape="153.60,548.53 155.65,552.96 157.33,555.87 159.48,558.46 162.93,561.91"/>
        <lane id=":70_1_1" index="1" speed="13.89" length="17.09" shape="150.68,549.84 152.88,554.59 154.68,557.72 156.99,560.50 160.70,564.20"/>
    </edge>
    <edge id=":705_0" function="internal">
        <lane id=":705_0_0" index="0" speed="3.65" length="4.67" shape="523.48,78.25 524.92,78.35 525.67,78.84 525.72,79.74 525.08,81.03"/>
    </edge>
    <edge id=":713_0" function="internal">
        <lane id=":713_0_0" index="0" speed="13.89" length="19.38" shape="360.62,106.20 355.37,102.88 350.65,101.35 346.37,100.92 342.46,100.95"/>
    </edge>
    <edge id=":713_1" function="internal">
        <lane id=":713_1_0" index="0" speed="13.89" length="21.58" shape="360.62,106.20 356.03,102.00 353.16,98.19 350.84,93.92 347.86,88.34"/>
        <lane id=":713_1_1" index="1" speed="13.89" length="21.58" shape="362.62,103.69 358.14,99.64 355.55,96.15 353.50,92.19 350.64,86.76"/>
    </edge>
    <edge id=":713_3" function="internal">
        <lane id=":713_3_0" index="0" speed="3.65" length="1.44" shape="362.62,103.69 362.18,102.32"/>
    </edge>
    <edge id=":713_11" function="internal">
        <lane id=":713_11_0" index="0" speed="3.65" length="3.23" shape="362.18,102.32 362.36,101.45 363.18,101.07 364.61,101.19"/>
    </edge>
    <edge id=":713_4" function="internal">
        <lane id=":713_4_0" index="0" speed="13.89" length="19.17" shape="356.21,83.59 358.74,88.51 360.42,91.99 362.60,95.04 366.61,98.69"/>
        <lane id=":713_4_1" index="1" speed="13.89" length="19.17" shape="353.43,85.18 356.14,90.41 357.97,94.09 360.32,97.32 364.61,101.19"/>
    </edge>
    <edge id=":713_6" function="internal">
        <lane id=":713_6_0" index="0" speed="9.11" length="6.13" shape="353.43,85.18 355.64,90.90"/>
    </edge>
    <edge id=":713_7" function="internal">
        <lane id=":713_7_0" index="0" speed="3.65" length="1.44" shape="353.43,85.18 353.32,86.61"/>
    </edge>
    <edge id=":713_12" function="internal">
        <lane id=":713_12_0" index="0" speed="9.11" length="19.81" shape="355.64,90.90 356.07,92.02 355.12,96.92 350.59,99.90 342.46,100.95"/>
    </edge>
    <edge id=":713_13" function="internal">
        <lane id=":713_13_0" index="0" speed="3.65" length="3.23" shape="353.32,86.61 352.83,87.36 351.93,87.40 350.64,86.76"/>
    </edge>
    <edge id=":713_8" function="internal">
        <lane id=":713_8_0" index="0" speed="6.99" length="14.71" shape="342.44,97.75 346.80,97.13 349.15,95.35 349.51,92.42 347.86,88.34"/>
    </edge>
    <edge id=":713_9" function="internal">
        <lane id=":713_9_0" index="0" speed="13.89" length="23.05" shape="342.44,97.75 346.91,97.39 352.47,97.12 358.55,98.02 364.61,101.19"/>
    </edge>
    <edge id=":713_10" function="internal">
        <lane id=":713_10_0" index="0" speed="3.65" length="1.44" shape="342.44,97.75 343.64,98.54"/>
    </edge>
    <edge id=":713_14" function="internal">
        <lane id=":713_14_0" index="0" speed="3.65" length="3.23" shape="343.64,98.54 344.05,99.34 343.66,100.14 342.46,100.95"/>
    </edge>
    <edge id=":718_0" function="internal">
        <lane id=":718_0_0" index="0" speed="13.89" length="0.74" shape="61.30,226.20 61.12,226.33 61.01,226.43 60.92,226.55 60.82,226.74"/>
    </edge>
    <edge id=":718_1" function="internal">
        <lane id=":718_1_0" index="0" speed="8.13" length="2.22" shape="58.01,225.21 58.33,224.64 58.60,224.27 58.93,223.96 59.46,223.58"/>
    </edge>
    <edge id=":724_0" function="internal">
        <lane id=":724_0_0" index="0" speed="13.89" length="16.42" shape="274.01,101.50 270.05,101.80 265.88,102.58 261.81,103.77 258.15,105.29"/>
    </edge>
    <edge id=":724_1" function="internal">
        <lane id=":724_1_0" index="0" speed="13.89" length="19.07" shape="255.30,99.56 261.05,97.61 265.91,97.38 270.14,97.93 273.99,98.30"/>
    </edge>
    <edge id=":730_0" function="internal">
        <lane id=":730_0_0" index="0" speed="9.09" length="16.59" shape="388.82,811.97 384.61,811.40 380.99,812.34 377.94,814.81 375.48,818.79"/>
    </edge>
    <edge id=":730_1" function="internal">
        <lane id=":730_1_0" index="0" speed="13.89" length="29.03" shape="388.82,811.97 381.07,809.73 372.99,807.58 365.78,805.96 360.61,805.36"/>
    </edge>
    <edge id=":730_2" function="internal">
        <lane id=":730_2_0" index="0" speed="3.65" length="1.44" shape="389.73,808.90 388.80,807.79"/>
    </edge>
    <edge id=":730_11" function="internal">
        <lane id=":730_11_0" index="0" speed="3.65" length="3.23" shape="388.80,807.79 388.65,806.91 389.26,806.26 390.64,805.83"/>
    </edge>
    <edge id=":730_3" function="internal">
        <lane id=":730_3_0" index="0" speed="13.89" length="30.88" shape="360.52,798.96 368.24,799.10 376.18,799.75 384.05,800.95 391.54,802.76"/>
        <lane id=":730_3_1" index="1" speed="13.89" length="30.88" shape="360.57,802.16 368.13,802.27 375.75,802.88 383.30,804.04 390.64,805.83"/>
    </edge>
    <edge id=":730_5" function="internal">
        <lane id=":730_5_0" index="0" speed="9.18" length="10.72" shape="360.57,802.16 368.49,803.01 370.84,804.45"/>
    </edge>
    <edge id=":730_6" function="internal">
        <lane id=":730_6_0" index="0" speed="3.65" length="1.44" shape="360.57,802.16 361.78,802.94"/>
    </edge>
    <edge id=":730_12" function="internal">
        <lane id=":730_12_0" index="0" speed="9.18" length="14.75" shape="370.84,804.45 373.13,805.85 374.49,810.66 372.57,817.45"/>
    </edge>
    <edge id=":730_13" function="internal">
        <lane id=":730_13_0" index="0" speed="3.65" length="3.23" shape="361.78,802.94 362.19,803.73 361.80,804.54 360.61,805.36"/>
    </edge>
    <edge id=":730_7" function="internal">
        <lane id=":730_7_0" index="0" speed="7.13" length="14.78" shape="366.75,814.79 368.01,810.61 367.41,807.64 364.94,805.89 360.61,805.36"/>
    </edge>
    <edge id=":730_8" function="internal">
        <lane id=":730_8_0" index="0" speed="12.18" length="30.52" shape="366.75,814.79 371.23,807.65 376.85,803.26 383.62,801.63 391.54,802.76"/>
        <lane id=":730_8_1" index="1" speed="11.24" length="25.88" shape="369.66,816.12 373.47,810.03 378.23,806.29 383.95,804.89 390.64,805.83"/>
    </edge>
    <edge id=":730_10" function="internal">
        <lane id=":730_10_0" index="0" speed="3.65" length="2.34" shape="369.66,816.12 370.89,815.36 371.78,815.33"/>
    </edge>
    <edge id=":730_14" function="internal">
        <lane id=":730_14_0" index="0" speed="3.65" length="2.34" shape="371.78,815.33 372.34,816.03 372.57,817.45"/>
    </edge>
    <edge id=":736_0" function="internal">
        <lane id=":736_0_0" index="0" speed="3.65" length="4.67" shape="239.14,863.78 237.74,864.12 236.88,863.88 236.56,863.04 236.78,861.62"/>
    </edge>
    <edge id=":753_0" function="internal">
        <lane id=":753_0_0" index="0" speed="3.65" length="4.67" shape="348.59,665.78 347.70,666.90 346.86,667.23 346.10,666.77 345.41,665.50"/>
    </edge>
    <edge id=":857_0" function="internal">
        <lane id=":857_0_0" index="0" speed="3.65" length="4.67" shape="599.38,295.78 599.50,297.21 599.12,298.02 598.25,298.21 596.88,297.76"/>
    </edge>
    <edge id=":861_0" function="internal">
        <lane id=":861_0_0" index="0" speed="3.65" length="4.67" shape="586.86,145.92 588.14,145.25 589.03,145.29 589.54,146.02 589.66,147.46"/>
    </edge>
    <edge id=":87_0" function="internal">
        <lane id=":87_0_0" index="0" speed="7.12" length="14.78" shape="115.68,479.60 113.37,475.89 110.74,474.40 107.81,475.11 104.56,478.03"/>
    </edge>
    <edge id=":87_1" function="internal">
        <lane id=":87_1_0" index="0" speed="13.89" length="29.60" shape="115.68,479.60 111.93,472.88 107.21,467.32 101.52,462.90 94.87,459.64"/>
    </edge>
    <edge id=":87_2" function="internal">
        <lane id=":87_2_0" index="0" speed="13.89" length="34.13" shape="115.68,479.60 114.21,473.06 113.06,462.77 112.51,452.42 112.82,445.72"/>
    </edge>
    <edge id=":87_3" function="internal">
        <lane id=":87_3_0" index="0" speed="10.64" length="29.87" shape="115.68,479.60 113.34,471.44 114.61,465.37 119.42,461.08 127.69,458.24"/>
    </edge>
    <edge id=":87_4" function="internal">
        <lane id=":87_4_0" index="0" speed="3.65" length="2.34" shape="115.68,479.60 115.92,478.17 116.48,477.48"/>
    </edge>
    <edge id=":87_27" function="internal">
        <lane id=":87_27_0" index="0" speed="3.65" length="2.34" shape="116.48,477.48 117.38,477.52 118.60,478.29"/>
    </edge>
    <edge id=":87_5" function="internal">
        <lane id=":87_5_0" index="0" speed="8.26" length="17.52" shape="129.08,464.48 124.12,466.27 121.21,468.95 120.34,472.52 121.52,476.98"/>
    </edge>
    <edge id=":87_6" function="internal">
        <lane id=":87_6_0" index="0" speed="13.89" length="28.52" shape="129.08,464.48 122.04,466.45 115.58,469.21 109.74,473.00 104.56,478.03"/>
    </edge>
    <edge id=":87_7" function="internal">
        <lane id=":87_7_0" index="0" speed="13.89" length="34.82" shape="129.08,464.48 120.28,464.90 110.07,463.54 100.81,461.45 94.87,459.64"/>
    </edge>
    <edge id=":87_8" function="internal">
        <lane id=":87_8_0" index="0" speed="9.58" length="8.02" shape="128.39,461.36 120.52,461.73 120.39,461.66"/>
    </edge>
    <edge id=":87_9" function="internal">
        <lane id=":87_9_0" index="0" speed="3.65" length="1.44" shape="128.39,461.36 127.04,460.84"/>
    </edge>
    <edge id=":87_28" function="internal">
        <lane id=":87_28_0" index="0" speed="9.58" length="19.86" shape="120.39,461.66 115.09,459.02 112.42,453.58 112.82,445.72"/>
    </edge>
    <edge id=":87_29" function="internal">
        <lane id=":87_29_0" index="0" speed="3.65" length="3.23" shape="127.04,460.84 126.48,460.15 126.69,459.28 127.69,458.24"/>
    </edge>
    <edge id=":87_10" function="internal">
        <lane id=":87_10_0" index="0" speed="7.12" length="14.78" shape="119.06,447.14 118.67,451.49 119.87,454.27 122.64,455.48 126.99,455.12"/>
    </edge>
    <edge id=":87_11" function="internal">
        <lane id=":87_11_0" index="0" speed="13.89" length="30.41" shape="119.06,447.14 117.93,454.64 117.92,462.30 119.09,469.84 121.52,476.98"/>
    </edge>
    <edge id=":87_12" function="internal">
        <lane id=":87_12_0" index="0" speed="13.89" length="33.61" shape="119.06,447.14 116.76,455.01 113.39,463.38 109.23,471.35 104.56,478.03"/>
        <lane id=":87_12_1" index="1" speed="13.89" length="33.61" shape="115.94,446.43 113.75,454.08 110.61,461.99 106.68,469.50 102.12,475.97"/>
    </edge>
    <edge id=":87_14" function="internal">
        <lane id=":87_14_0" index="0" speed="10.77" length="13.31" shape="115.94,446.43 112.95,454.56 109.81,457.98"/>
    </edge>
    <edge id=":87_15" function="internal">
        <lane id=":87_15_0" index="0" speed="3.65" length="1.44" shape="115.94,446.43 114.89,447.42"/>
    </edge>
    <edge id=":87_30" function="internal">
        <lane id=":87_30_0" index="0" speed="10.77" length="15.98" shape="109.81,457.98 108.44,459.47 102.41,461.16 94.87,459.64"/>
    </edge>
    <edge id=":87_31" function="internal">
        <lane id=":87_31_0" index="0" speed="3.65" length="3.23" shape="114.89,447.42 114.02,447.63 113.33,447.06 112.82,445.72"/>
    </edge>
    <edge id=":87_16" function="internal">
        <lane id=":87_16_0" index="0" speed="9.71" length="23.61" shape="96.00,456.64 101.99,457.82 106.79,456.40 110.40,452.36 112.82,445.72"/>
    </edge>
    <edge id=":87_17" function="internal">
        <lane id=":87_17_0" index="0" speed="13.89" length="31.58" shape="96.00,456.64 101.44,457.46 109.59,457.36 118.69,456.52 126.99,455.12"/>
        <lane id=":87_17_1" index="1" speed="13.89" length="31.58" shape="96.00,456.64 101.55,457.94 109.94,458.92 119.28,459.16 127.69,458.24"/>
    </edge>
    <edge id=":87_19" function="internal">
        <lane id=":87_19_0" index="0" speed="13.89" length="4.40" shape="96.00,456.64 99.95,458.58"/>
    </edge>
    <edge id=":87_20" function="internal">
        <lane id=":87_20_0" index="0" speed="9.46" length="3.65" shape="96.00,456.64 99.22,458.36"/>
    </edge>
    <edge id=":87_21" function="internal">
        <lane id=":87_21_0" index="0" speed="3.65" length="1.44" shape="96.00,456.64 96.84,457.81"/>
    </edge>
    <edge id=":87_32" function="internal">
        <lane id=":87_32_0" index="0" speed="13.89" length="27.72" shape="99.95,458.58 103.23,460.19 109.41,464.98 114.53,471.01 118.60,478.29"/>
    </edge>
    <edge id=":87_33" function="internal">
        <lane id=":87_33_0" index="0" speed="9.46" length="21.85" shape="99.22,458.36 102.76,460.26 106.03,464.68 105.82,469.92 102.12,475.97"/>
    </edge>
    <edge id=":87_34" function="internal">
        <lane id=":87_34_0" index="0" speed="3.65" length="3.23" shape="96.84,457.81 96.93,458.70 96.27,459.31 94.87,459.64"/>
    </edge>
    <edge id=":87_22" function="internal">
        <lane id=":87_22_0" index="0" speed="7.52" length="15.63" shape="97.23,471.84 99.80,467.86 100.26,464.50 98.62,461.76 94.87,459.64"/>
    </edge>
    <edge id=":87_23" function="internal">
        <lane id=":87_23_0" index="0" speed="13.89" length="30.55" shape="97.23,471.84 102.23,465.22 107.02,457.74 110.82,450.78 112.82,445.72"/>
    </edge>
    <edge id=":87_24" function="internal">
        <lane id=":87_24_0" index="0" speed="13.89" length="3.50" shape="99.67,473.90 102.23,471.51"/>
    </edge>
    <edge id=":87_25" function="internal">
        <lane id=":87_25_0" index="0" speed="9.18" length="3.01" shape="99.67,473.90 101.94,471.93"/>
    </edge>
    <edge id=":87_26" function="internal">
        <lane id=":87_26_0" index="0" speed="3.65" length="1.44" shape="99.67,473.90 101.06,473.50"/>
    </edge>
    <edge id=":87_35" function="internal">
        <lane id=":87_35_0" index="0" speed="13.89" length="29.06" shape="102.23,471.51 105.40,468.54 112.44,464.02 120.10,460.53 127.69,458.24"/>
    </edge>
    <edge id=":87_36" function="internal">
        <lane id=":87_36_0" index="0" speed="9.18" length="22.49" shape="101.94,471.93 105.01,469.26 109.94,468.44 114.47,471.45 118.60,478.29"/>
    </edge>
    <edge id=":87_37" function="internal">
        <lane id=":87_37_0" index="0" speed="3.65" length="3.23" shape="101.06,473.50 101.93,473.71 102.28,474.53 102.12,475.97"/>
    </edge>
    <edge id=":93_0" function="internal">
        <lane id=":93_0_0" index="0" speed="6.23" length="5.51" shape="7.39,426.63 6.11,425.96 5.17,425.05 4.57,423.88 4.30,422.46"/>
    </edge>
    <edge id=":93_1" function="internal">
        <lane id=":93_1_0" index="0" speed="3.98" length="1.84" shape="7.49,422.25 7.58,422.72 7.78,423.11 8.09,423.42 8.52,423.64"/>
    </edge>
    <edge id=":95_0" function="internal">
        <lane id=":95_0_0" index="0" speed="3.65" length="4.67" shape="237.63,433.65 238.98,434.17 239.54,434.86 239.33,435.73 238.33,436.77"/>
    </edge>
    <edge id=":972_0" function="internal">
        <lane id=":972_0_0" index="0" speed="3.65" length="4.67" shape="301.80,0.79 301.90,-0.65 302.40,-1.39 303.29,-1.44 304.58,-0.79"/>
    </edge>

    <edge id="-1083" from="1082" to="730" priority="-1">
        <lane id="-1083_0" index="0" speed="13.89" length="96.76" shape="481.62,839.37 388.82,811.97"/>
        <lane id="-1083_1" index="1" speed="13.89" length="96.76" shape="482.53,836.30 389.73,808.90"/>
    </edge>
    <edge id="-1085" from="1084" to="730" priority="-1">
        <lane id="-1085_0" index="0" speed="13.89" length="98.71" shape="325.63,904.52 366.75,814.79"/>
        <lane id="-1085_1" index="1" speed="13.89" length="98.71" shape="328.54,905.85 369.66,816.12"/>
    </edge>
    <edge id="-114" from="113" to="87" priority="-1">
        <lane id="-114_0" index="0" speed="13.89" length="57.41" shape="131.87,391.19 119.06,447.14"/>
        <lane id="-114_1" index="1" speed="13.89" length="57.41" shape="128.76,390.47 115.94,446.43"/>
    </edge>
    <edge id="-17" from="16" to="1" priority="-1">
        <lane id="-17_0" index="0" speed="13.89" length="103.88" shape="268.79,516.68 234.38,614.70"/>
        <lane id="-17_1" index="1" speed="13.89" length="103.88" shape="265.77,515.62 231.36,613.64"/>
    </edge>
    <edge id="-204" from="203" to="87" priority="-1">
        <lane id="-204_0" index="0" speed="13.89" length="100.07" shape="32.66,548.29 97.23,471.84"/>
        <lane id="-204_1" index="1" speed="13.89" length="100.07" shape="35.11,550.36 99.67,473.90"/>
    </edge>
    <edge id="-211" from="210" to="16" priority="-1">
        <lane id="-211_0" index="0" speed="13.89" length="68.10" shape="242.86,429.04 265.24,493.36"/>
    </edge>
    <edge id="-215" from="210" to="113" priority="-1">
        <lane id="-215_0" index="0" speed="13.89" length="86.11" shape="223.23,417.14 143.24,385.22"/>
        <lane id="-215_1" index="1" speed="13.89" length="86.11" shape="224.41,414.17 144.43,382.25"/>
    </edge>
    <edge id="-226" from="225" to="210" priority="-1">
        <lane id="-226_0" index="0" speed="13.89" length="57.79" shape="271.18,359.51 243.15,410.04"/>
    </edge>
    <edge id="-238" from="237" to="225" priority="-1">
        <lane id="-238_0" index="0" speed="13.89" length="107.69" shape="390.77,371.28 284.30,355.17"/>
    </edge>
    <edge id="-244" from="243" to="225" priority="-1">
        <lane id="-244_0" index="0" speed="13.89" length="100.30" shape="239.36,245.65 274.16,339.72"/>
        <lane id="-244_1" index="1" speed="13.89" length="100.30" shape="236.36,246.76 271.16,340.83"/>
    </edge>
    <edge id="-254" from="253" to="237" priority="-1">
        <lane id="-254_0" index="0" speed="13.89" length="88.69" shape="447.64,466.47 410.58,385.89"/>
    </edge>
    <edge id="-276" from="275" to="237" priority="-1">
        <lane id="-276_0" index="0" speed="13.89" length="61.41" shape="477.59,349.04 420.42,371.44"/>
        <lane id="-276_1" index="1" speed="13.89" length="61.41" shape="476.42,346.06 419.25,368.46"/>
    </edge>
    <edge id="-286" from="285" to="237" priority="-1">
        <lane id="-286_0" index="0" speed="13.89" length="89.89" shape="404.10,266.15 407.02,355.99"/>
    </edge>
    <edge id="-288" from="287" to="243" priority="-1">
        <lane id="-288_0" index="0" speed="13.89" length="108.11" shape="351.36,232.92 243.33,228.72"/>
    </edge>
    <edge id="-294" from="293" to="243" priority="-1">
        <lane id="-294_0" index="0" speed="13.89" length="73.78" shape="183.98,153.06 224.90,214.45"/>
        <lane id="-294_1" index="1" speed="13.89" length="73.78" shape="181.32,154.83 222.23,216.23"/>
    </edge>
    <edge id="-3" from="2" to="1" priority="-1">
        <lane id="-3_0" index="0" speed="13.89" length="51.03" shape="229.09,695.48 221.85,644.97"/>
        <lane id="-3_1" index="1" speed="13.89" length="51.03" shape="232.26,695.02 225.02,644.51"/>
    </edge>
    <edge id="-404" from="403" to="253" priority="-1">
        <lane id="-404_0" index="0" speed="13.89" length="55.07" shape="442.33,549.61 451.35,495.29"/>
    </edge>
    <edge id="-410" from="409" to="253" priority="-1">
        <lane id="-410_0" index="0" speed="13.89" length="66.46" shape="530.05,459.86 467.05,481.03"/>
        <lane id="-410_1" index="1" speed="13.89" length="66.46" shape="529.03,456.83 466.03,477.99"/>
    </edge>
    <edge id="-440" from="439" to="253" priority="-1">
        <lane id="-440_0" index="0" speed="13.89" length="67.92" shape="374.38,489.52 441.23,477.52"/>
        <lane id="-440_1" index="1" speed="13.89" length="67.92" shape="374.95,492.67 441.80,480.67"/>
    </edge>
    <edge id="-444" from="443" to="287" priority="-1">
        <lane id="-444_0" index="0" speed="13.89" length="73.29" shape="408.67,155.86 372.22,219.43"/>
    </edge>
    <edge id="-464" from="463" to="287" priority="-1">
        <lane id="-464_0" index="0" speed="13.89" length="109.87" shape="478.71,272.55 374.64,237.31"/>
    </edge>
    <edge id="-5" from="4" to="1" priority="-1">
        <lane id="-5_0" index="0" speed="13.89" length="75.96" shape="138.27,662.09 208.61,633.42"/>
    </edge>
    <edge id="-571" from="570" to="93" priority="-1">
        <lane id="-571_0" index="0" speed="13.89" length="71.55" shape="2.68,350.86 7.49,422.25"/>
    </edge>
    <edge id="-573" from="570" to="113" priority="-1">
        <lane id="-573_0" index="0" speed="13.89" length="112.05" shape="13.73,337.47 120.85,370.35"/>
    </edge>
    <edge id="-577" from="576" to="2" priority="-1">
        <lane id="-577_0" index="0" speed="13.89" length="96.06" shape="284.45,795.58 237.83,711.59"/>
    </edge>
    <edge id="-581" from="275" to="409" priority="-1">
        <lane id="-581_0" index="0" speed="13.89" length="101.62" shape="498.90,350.81 536.88,445.06"/>
        <lane id="-581_1" index="1" speed="13.89" length="101.62" shape="495.93,352.00 533.91,446.26"/>
    </edge>
    <edge id="-583" from="16" to="439" priority="-1">
        <lane id="-583_0" index="0" speed="13.89" length="72.38" shape="277.57,499.53 349.63,492.64"/>
        <lane id="-583_1" index="1" speed="13.89" length="72.38" shape="277.87,502.72 349.93,495.83"/>
    </edge>
    <edge id="-591" from="590" to="439" priority="-1">
        <lane id="-591_0" index="0" speed="13.89" length="65.94" shape="350.41,576.52 359.18,511.17"/>
        <lane id="-591_1" index="1" speed="13.89" length="65.94" shape="353.58,576.95 362.35,511.60"/>
    </edge>
    <edge id="-602" from="601" to="275" priority="-1">
        <lane id="-602_0" index="0" speed="13.89" length="95.55" shape="541.50,243.14 499.54,328.99"/>
        <lane id="-602_1" index="1" speed="13.89" length="95.55" shape="538.62,241.74 496.66,327.58"/>
    </edge>
    <edge id="-706" from="705" to="443" priority="-1">
        <lane id="-706_0" index="0" speed="13.89" length="115.64" shape="526.67,83.80 426.41,141.42"/>
        <lane id="-706_1" index="1" speed="13.89" length="115.64" shape="525.08,81.03 424.81,138.65"/>
    </edge>
    <edge id="-71" from="70" to="1" priority="-1">
        <lane id="-71_0" index="0" speed="13.89" length="76.12" shape="162.93,561.91 217.35,615.15"/>
        <lane id="-71_1" index="1" speed="13.89" length="76.12" shape="160.70,564.20 215.11,617.43"/>
    </edge>
    <edge id="-714" from="713" to="443" priority="-1">
        <lane id="-714_0" index="0" speed="13.89" length="52.46" shape="366.61,98.69 407.62,131.39"/>
        <lane id="-714_1" index="1" speed="13.89" length="52.46" shape="364.61,101.19 405.63,133.90"/>
    </edge>
    <edge id="-719" from="718" to="293" priority="-1">
        <lane id="-719_0" index="0" speed="13.89" length="123.45" shape="59.46,223.58 160.54,152.70"/>
    </edge>
    <edge id="-725" from="724" to="293" priority="-1">
        <lane id="-725_0" index="0" speed="13.89" length="79.10" shape="258.15,105.29 187.33,140.52"/>
    </edge>
    <edge id="-726" from="718" to="570" priority="-1">
        <lane id="-726_0" index="0" speed="13.89" length="112.18" shape="60.82,226.74 7.11,325.23"/>
    </edge>
    <edge id="-731" from="730" to="576" priority="-1">
        <lane id="-731_0" index="0" speed="13.89" length="62.10" shape="360.61,805.36 298.51,806.20"/>
    </edge>
    <edge id="-737" from="736" to="576" priority="-1">
        <lane id="-737_0" index="0" speed="13.89" length="70.74" shape="236.78,861.62 284.69,809.57"/>
    </edge>
    <edge id="-742" from="403" to="590" priority="-1">
        <lane id="-742_0" index="0" speed="13.89" length="75.98" shape="438.58,562.99 367.61,590.13"/>
        <lane id="-742_1" index="1" speed="13.89" length="75.98" shape="437.44,560.00 366.46,587.14"/>
    </edge>
    <edge id="-754" from="753" to="590" priority="-1">
        <lane id="-754_0" index="0" speed="13.89" length="61.92" shape="342.22,665.23 347.46,603.54"/>
        <lane id="-754_1" index="1" speed="13.89" length="61.92" shape="345.41,665.50 350.65,603.81"/>
    </edge>
    <edge id="-858" from="857" to="601" priority="-1">
        <lane id="-858_0" index="0" speed="13.89" length="71.21" shape="596.88,297.76 552.67,241.94"/>
    </edge>
    <edge id="-862" from="861" to="601" priority="-1">
        <lane id="-862_0" index="0" speed="13.89" length="82.56" shape="589.66,147.46 549.88,219.81"/>
    </edge>
    <edge id="-88" from="87" to="70" priority="-1">
        <lane id="-88_0" index="0" speed="13.89" length="78.41" shape="121.52,476.98 153.60,548.53"/>
        <lane id="-88_1" index="1" speed="13.89" length="78.41" shape="118.60,478.29 150.68,549.84"/>
    </edge>
    <edge id="-94" from="93" to="87" priority="-1">
        <lane id="-94_0" index="0" speed="13.89" length="93.50" shape="8.52,423.64 96.00,456.64"/>
    </edge>
    <edge id="-96" from="95" to="87" priority="-1">
        <lane id="-96_0" index="0" speed="13.89" length="112.66" shape="239.03,439.89 129.08,464.48"/>
        <lane id="-96_1" index="1" speed="13.89" length="112.66" shape="238.33,436.77 128.39,461.36"/>
    </edge>
    <edge id="-965" from="724" to="713" priority="-1">
        <lane id="-965_0" index="0" speed="13.89" length="68.45" shape="273.99,98.30 342.44,97.75"/>
    </edge>
    <edge id="-973" from="972" to="713" priority="-1">
        <lane id="-973_0" index="0" speed="13.89" length="98.87" shape="307.36,-2.37 356.21,83.59"/>
        <lane id="-973_1" index="1" speed="13.89" length="98.87" shape="304.58,-0.79 353.43,85.18"/>
    </edge>
    <edge id="1083" from="730" to="1082" priority="-1">
        <lane id="1083_0" index="0" speed="13.89" length="96.76" shape="391.54,802.76 484.34,830.17"/>
        <lane id="1083_1" index="1" speed="13.89" length="96.76" shape="390.64,805.83 483.43,833.24"/>
    </edge>
    <edge id="1085" from="730" to="1084" priority="-1">
        <lane id="1085_0" index="0" speed="13.89" length="98.71" shape="375.48,818.79 334.35,908.52"/>
        <lane id="1085_1" index="1" speed="13.89" length="98.71" shape="372.57,817.45 331.44,907.19"/>
    </edge>
    <edge id="114" from="87" to="113" priority="-1">
        <lane id="114_0" index="0" speed="13.89" length="57.41" shape="112.82,445.72 125.64,389.76"/>
    </edge>
    <edge id="17" from="1" to="16" priority="-1">
        <lane id="17_0" index="0" speed="13.89" length="103.88" shape="228.34,612.58 262.75,514.56"/>
    </edge>
    <edge id="204" from="87" to="203" priority="-1">
        <lane id="204_0" index="0" speed="13.89" length="100.07" shape="104.56,478.03 40.00,554.49"/>
        <lane id="204_1" index="1" speed="13.89" length="100.07" shape="102.12,475.97 37.55,552.42"/>
    </edge>
    <edge id="211" from="16" to="210" priority="-1">
        <lane id="211_0" index="0" speed="13.89" length="68.10" shape="262.22,494.41 239.84,430.09"/>
    </edge>
    <edge id="215" from="113" to="210" priority="-1">
        <lane id="215_0" index="0" speed="13.89" length="86.11" shape="145.62,379.28 225.60,411.19"/>
    </edge>
    <edge id="226" from="210" to="225" priority="-1">
        <lane id="226_0" index="0" speed="13.89" length="57.79" shape="237.55,406.94 265.59,356.41"/>
        <lane id="226_1" index="1" speed="13.89" length="57.79" shape="240.35,408.49 268.39,357.96"/>
    </edge>
    <edge id="238" from="225" to="237" priority="-1">
        <lane id="238_0" index="0" speed="13.89" length="107.69" shape="284.78,352.01 391.25,368.12"/>
    </edge>
    <edge id="244" from="225" to="243" priority="-1">
        <lane id="244_0" index="0" speed="13.89" length="100.30" shape="268.16,341.94 233.35,247.87"/>
    </edge>
    <edge id="254" from="237" to="253" priority="-1">
        <lane id="254_0" index="0" speed="13.89" length="88.69" shape="413.49,384.55 450.54,465.13"/>
    </edge>
    <edge id="276" from="237" to="275" priority="-1">
        <lane id="276_0" index="0" speed="13.89" length="61.41" shape="416.91,362.51 474.09,340.10"/>
        <lane id="276_1" index="1" speed="13.89" length="61.41" shape="418.08,365.48 475.26,343.08"/>
    </edge>
    <edge id="286" from="237" to="285" priority="-1">
        <lane id="286_0" index="0" speed="13.89" length="89.89" shape="400.62,356.20 397.70,266.36"/>
        <lane id="286_1" index="1" speed="13.89" length="89.89" shape="403.82,356.09 400.90,266.25"/>
    </edge>
    <edge id="288" from="243" to="287" priority="-1">
        <lane id="288_0" index="0" speed="13.89" length="108.11" shape="243.58,222.32 351.61,226.52"/>
        <lane id="288_1" index="1" speed="13.89" length="108.11" shape="243.46,225.52 351.49,229.72"/>
    </edge>
    <edge id="294" from="243" to="293" priority="-1">
        <lane id="294_0" index="0" speed="13.89" length="73.78" shape="216.91,219.78 175.99,158.38"/>
        <lane id="294_1" index="1" speed="13.89" length="73.78" shape="219.57,218.00 178.65,156.61"/>
    </edge>
    <edge id="3" from="1" to="2" priority="-1">
        <lane id="3_0" index="0" speed="13.89" length="51.03" shape="228.18,644.06 235.42,694.57"/>
    </edge>
    <edge id="404" from="253" to="403" priority="-1">
        <lane id="404_0" index="0" speed="13.89" length="55.07" shape="454.51,495.81 445.49,550.14"/>
    </edge>
    <edge id="410" from="253" to="409" priority="-1">
        <lane id="410_0" index="0" speed="13.89" length="66.46" shape="463.99,471.93 527.00,450.76"/>
        <lane id="410_1" index="1" speed="13.89" length="66.46" shape="465.01,474.96 528.02,453.80"/>
    </edge>
    <edge id="440" from="253" to="439" priority="-1">
        <lane id="440_0" index="0" speed="13.89" length="67.92" shape="442.93,486.97 376.08,498.97"/>
        <lane id="440_1" index="1" speed="13.89" length="67.92" shape="442.36,483.82 375.51,495.82"/>
    </edge>
    <edge id="444" from="287" to="443" priority="-1">
        <lane id="444_0" index="0" speed="13.89" length="73.29" shape="366.66,216.25 403.12,152.67"/>
        <lane id="444_1" index="1" speed="13.89" length="73.29" shape="369.44,217.84 405.90,154.27"/>
    </edge>
    <edge id="464" from="287" to="463" priority="-1">
        <lane id="464_0" index="0" speed="13.89" length="109.87" shape="376.69,231.25 480.76,266.48"/>
        <lane id="464_1" index="1" speed="13.89" length="109.87" shape="375.66,234.28 479.73,269.51"/>
    </edge>
    <edge id="5" from="1" to="4" priority="-1">
        <lane id="5_0" index="0" speed="13.89" length="75.96" shape="209.82,636.39 139.47,665.05"/>
    </edge>
    <edge id="571" from="93" to="570" priority="-1">
        <lane id="571_0" index="0" speed="13.89" length="71.55" shape="4.30,422.46 -0.52,351.08"/>
    </edge>
    <edge id="573" from="113" to="570" priority="-1">
        <lane id="573_0" index="0" speed="13.89" length="112.05" shape="118.97,376.47 11.85,343.59"/>
        <lane id="573_1" index="1" speed="13.89" length="112.05" shape="119.91,373.41 12.79,340.53"/>
    </edge>
    <edge id="577" from="2" to="576" priority="-1">
        <lane id="577_0" index="0" speed="13.89" length="96.06" shape="240.63,710.03 287.24,794.02"/>
    </edge>
    <edge id="581" from="409" to="275" priority="-1">
        <lane id="581_0" index="0" speed="13.89" length="101.62" shape="527.97,448.65 490.00,354.39"/>
        <lane id="581_1" index="1" speed="13.89" length="101.62" shape="530.94,447.45 492.97,353.20"/>
    </edge>
    <edge id="583" from="439" to="16" priority="-1">
        <lane id="583_0" index="0" speed="13.89" length="72.38" shape="350.54,502.20 278.48,509.09"/>
        <lane id="583_1" index="1" speed="13.89" length="72.38" shape="350.23,499.01 278.18,505.90"/>
    </edge>
    <edge id="591" from="439" to="590" priority="-1">
        <lane id="591_0" index="0" speed="13.89" length="65.94" shape="365.52,512.02 356.76,577.38"/>
    </edge>
    <edge id="602" from="275" to="601" priority="-1">
        <lane id="602_0" index="0" speed="13.89" length="95.55" shape="493.79,326.18 535.75,240.33"/>
    </edge>
    <edge id="706" from="443" to="705" priority="-1">
        <lane id="706_0" index="0" speed="13.89" length="115.64" shape="421.63,133.10 521.89,75.48"/>
        <lane id="706_1" index="1" speed="13.89" length="115.64" shape="423.22,135.87 523.48,78.25"/>
    </edge>
    <edge id="71" from="1" to="70" priority="-1">
        <lane id="71_0" index="0" speed="13.89" length="76.12" shape="210.63,622.01 156.22,568.77"/>
        <lane id="71_1" index="1" speed="13.89" length="76.12" shape="212.87,619.72 158.46,566.49"/>
    </edge>
    <edge id="714" from="443" to="713" priority="-1">
        <lane id="714_0" index="0" speed="13.89" length="52.46" shape="401.64,138.90 360.62,106.20"/>
        <lane id="714_1" index="1" speed="13.89" length="52.46" shape="403.63,136.40 362.62,103.69"/>
    </edge>
    <edge id="719" from="293" to="718" priority="-1">
        <lane id="719_0" index="0" speed="13.89" length="123.45" shape="162.37,155.32 61.30,226.20"/>
    </edge>
    <edge id="725" from="293" to="724" priority="-1">
        <lane id="725_0" index="0" speed="13.89" length="79.10" shape="184.48,134.79 255.30,99.56"/>
        <lane id="725_1" index="1" speed="13.89" length="79.10" shape="185.90,137.65 256.72,102.43"/>
    </edge>
    <edge id="726" from="570" to="718" priority="-1">
        <lane id="726_0" index="0" speed="13.89" length="112.18" shape="4.30,323.70 58.01,225.21"/>
    </edge>
    <edge id="731" from="576" to="730" priority="-1">
        <lane id="731_0" index="0" speed="13.89" length="62.10" shape="298.43,799.80 360.52,798.96"/>
        <lane id="731_1" index="1" speed="13.89" length="62.10" shape="298.47,803.00 360.57,802.16"/>
    </edge>
    <edge id="737" from="576" to="736" priority="-1">
        <lane id="737_0" index="0" speed="13.89" length="70.74" shape="287.04,811.73 239.14,863.78"/>
    </edge>
    <edge id="742" from="590" to="403" priority="-1">
        <lane id="742_0" index="0" speed="13.89" length="75.98" shape="365.32,584.15 436.29,557.01"/>
    </edge>
    <edge id="754" from="590" to="753" priority="-1">
        <lane id="754_0" index="0" speed="13.89" length="61.92" shape="353.84,604.08 348.59,665.78"/>
    </edge>
    <edge id="858" from="601" to="857" priority="-1">
        <lane id="858_0" index="0" speed="13.89" length="71.21" shape="555.18,239.95 599.38,295.78"/>
    </edge>
    <edge id="862" from="601" to="861" priority="-1">
        <lane id="862_0" index="0" speed="13.89" length="82.56" shape="544.27,216.72 584.05,144.38"/>
        <lane id="862_1" index="1" speed="13.89" length="82.56" shape="547.08,218.27 586.86,145.92"/>
    </edge>
    <edge id="88" from="70" to="87" priority="-1">
        <lane id="88_0" index="0" speed="13.89" length="78.41" shape="147.76,551.15 115.68,479.60"/>
    </edge>
    <edge id="94" from="87" to="93" priority="-1">
        <lane id="94_0" index="0" speed="13.89" length="93.50" shape="94.87,459.64 7.39,426.63"/>
    </edge>
    <edge id="96" from="87" to="95" priority="-1">
        <lane id="96_0" index="0" speed="13.89" length="112.66" shape="126.99,455.12 236.93,430.53"/>
        <lane id="96_1" index="1" speed="13.89" length="112.66" shape="127.69,458.24 237.63,433.65"/>
    </edge>
    <edge id="965" from="713" to="724" priority="-1">
        <lane id="965_0" index="0" speed="13.89" length="68.45" shape="342.46,100.95 274.01,101.50"/>
    </edge>
    <edge id="973" from="713" to="972" priority="-1">
        <lane id="973_0" index="0" speed="13.89" length="98.87" shape="347.86,88.34 299.02,2.37"/>
        <lane id="973_1" index="1" speed="13.89" length="98.87" shape="350.64,86.76 301.80,0.79"/>
    </edge>

    <tlLogic id="1" type="static" programID="0" offset="0">
        <phase duration="18" state="GGGgGrrrrrrrrrrr"/>
        <phase duration="3"  state="yyyyyrrrrrrrrrrr"/>
        <phase duration="20" state="rrrrrrrrGGGgGrrr"/>
        <phase duration="3"  state="rrrrrrrrGyyyyrrr"/>
        <phase duration="20" state="rrrrGGGgGrrrrrrr"/>
        <phase duration="3"  state="rrrryyyyyrrrrrrr"/>
        <phase duration="20" state="GrrrrrrrrrrrGGGg"/>
        <phase duration="3"  state="Grrrrrrrrrrryyyy"/>
    </tlLogic>
    <tlLogic id="225" type="static" programID="0" offset="0">
        <phase duration="27" state="GrrrrrGGg"/>
        <phase duration="3"  state="yrrrrrGyy"/>
        <phase duration="27" state="rrrGGgGrr"/>
        <phase duration="3"  state="rrrGyyyrr"/>
        <phase duration="27" state="GGgGrrrrr"/>
        <phase duration="3"  state="Gyyyrrrrr"/>
    </tlLogic>
    <tlLogic id="237" type="static" programID="0" offset="0">
        <phase duration="38" state="rrrrrGGggrrrrGGGgg"/>
        <phase duration="3"  state="rrrrryyggrrrryyygg"/>
        <phase duration="6"  state="rrrrrrrGGrrrrrrrGG"/>
        <phase duration="3"  state="rrrrrrryyrrrrrrryy"/>
        <phase duration="37" state="GGGggrrrrGGggrrrrr"/>
        <phase duration="3"  state="yyyyyrrrryyyyrrrrr"/>
    </tlLogic>
    <tlLogic id="253" type="static" programID="0" offset="0">
        <phase duration="42" state="GGGggrrrrGGGggrrrr"/>
        <phase duration="3"  state="yyyyyrrrryyyyyrrrr"/>
        <phase duration="42" state="rrrrrGGggrrrrrGGgg"/>
        <phase duration="3"  state="rrrrryyyyrrrrryyyy"/>
    </tlLogic>
    <tlLogic id="275" type="static" programID="0" offset="0">
        <phase duration="38" state="rrrGGGgGgg"/>
        <phase duration="3"  state="rrryyyyGgg"/>
        <phase duration="6"  state="rrrrrrrGGG"/>
        <phase duration="3"  state="rrrrrrryyy"/>
        <phase duration="37" state="GGgGrrrrrr"/>
        <phase duration="3"  state="yyyGrrrrrr"/>
    </tlLogic>
    <tlLogic id="439" type="static" programID="0" offset="0">
        <phase duration="42" state="GGGgGGggrrr"/>
        <phase duration="3"  state="Gyyyyyyyrrr"/>
        <phase duration="42" state="GrrrrrrrGGg"/>
        <phase duration="3"  state="Grrrrrrryyy"/>
    </tlLogic>
    <tlLogic id="443" type="static" programID="0" offset="0">
        <phase duration="38" state="GggrrrrGGGg"/>
        <phase duration="3"  state="Gggrrrryyyy"/>
        <phase duration="6"  state="GGGrrrrrrrr"/>
        <phase duration="3"  state="yyyrrrrrrrr"/>
        <phase duration="37" state="rrrGGGgGrrr"/>
        <phase duration="3"  state="rrryyyyGrrr"/>
    </tlLogic>
    <tlLogic id="590" type="static" programID="0" offset="0">
        <phase duration="42" state="rrrGGgGGgg"/>
        <phase duration="3"  state="rrrGyyyyyy"/>
        <phase duration="42" state="GGgGrrrrrr"/>
        <phase duration="3"  state="yyyGrrrrrr"/>
    </tlLogic>
    <tlLogic id="713" type="static" programID="0" offset="0">
        <phase duration="42" state="GGGgGGggrrr"/>
        <phase duration="3"  state="Gyyyyyyyrrr"/>
        <phase duration="42" state="GrrrrrrrGGg"/>
        <phase duration="3"  state="Grrrrrrryyy"/>
    </tlLogic>
    <tlLogic id="730" type="static" programID="0" offset="0">
        <phase duration="42" state="GGgGGggrrrr"/>
        <phase duration="3"  state="Gyyyyyyrrrr"/>
        <phase duration="42" state="GrrrrrrGGGg"/>
        <phase duration="3"  state="Grrrrrryyyy"/>
    </tlLogic>
    <tlLogic id="87" type="static" programID="0" offset="0">
        <phase duration="21" state="rrrrrrrrrrGGGGggrrrrrrGGggg"/>
        <phase duration="3"  state="rrrrrrrrrryyyyggrrrrrryyggg"/>
        <phase duration="6"  state="rrrrrrrrrrrrrrGGrrrrrrrrGGG"/>
        <phase duration="3"  state="rrrrrrrrrrrrrryyrrrrrrrryyy"/>
        <phase duration="21" state="rrrrrGGGggrrrrrrGGGgggrrrrr"/>
        <phase duration="3"  state="rrrrryyyggrrrrrryyygggrrrrr"/>
        <phase duration="6"  state="rrrrrrrrGGrrrrrrrrrGGGrrrrr"/>
        <phase duration="3"  state="rrrrrrrryyrrrrrrrrryyyrrrrr"/>
        <phase duration="21" state="GGGGgGrrrrrrrrrrrrrrrrrrrrr"/>
        <phase duration="3"  state="yyyyyyrrrrrrrrrrrrrrrrrrrrr"/>
    </tlLogic>

    <junction id="1" type="traffic_light" x="224.37" y="628.73" incLanes="-3_0 -3_1 -17_0 -17_1 -71_0 -71_1 -5_0" intLanes=":1_0_0 :1_1_0 :1_2_0 :1_16_0 :1_4_0 :1_5_0 :1_6_0 :1_17_0 :1_8_0 :1_9_0 :1_10_0 :1_18_0 :1_12_0 :1_13_0 :1_14_0 :1_19_0" shape="220.26,645.19 229.77,643.83 229.16,637.64 229.36,633.05 230.24,629.27 231.69,625.56 233.61,621.13 235.89,615.23 226.83,612.05 225.87,614.20 224.73,615.62 223.42,616.31 221.94,616.27 220.29,615.50 218.47,614.00 209.52,623.15 211.11,625.00 211.97,626.69 212.09,628.23 211.47,629.62 210.11,630.86 208.01,631.94 210.42,637.87 213.00,637.13 215.21,637.18 217.04,638.01 218.49,639.62 219.56,642.01" radius="8.00">
        <request index="0"  response="0000000000000000" foes="1000010000100000" cont="0"/>
        <request index="1"  response="0000000000000000" foes="0110110001100000" cont="0"/>
        <request index="2"  response="0000000000000000" foes="0110001111100000" cont="0"/>
        <request index="3"  response="0100001000010000" foes="0100001000010000" cont="1"/>
        <request index="4"  response="0000000000000000" foes="0100001000001000" cont="0"/>
        <request index="5"  response="0000000000000111" foes="1100011000000111" cont="0"/>
        <request index="6"  response="0000000000000110" foes="0010111000000110" cont="0"/>
        <request index="7"  response="0010000100000100" foes="0010000100000100" cont="1"/>
        <request index="8"  response="0000000000000100" foes="0010000010000100" cont="0"/>
        <request index="9"  response="0000000001110100" foes="0110000001111100" cont="0"/>
        <request index="10" response="0000000001100011" foes="1110000001100011" cont="0"/>
        <request index="11" response="0000000001000010" foes="0000000001000010" cont="1"/>
        <request index="12" response="0000000000000000" foes="0000000000000000" cont="0"/>
        <request index="13" response="0000011101000110" foes="0000011111000110" cont="0"/>
        <request index="14" response="0000011000110110" foes="0000011000111110" cont="0"/>
        <request index="15" response="0000010000100001" foes="0000010000100001" cont="1"/>
    </junction>
    <junction id="1082" type="priority" x="482.98" y="834.77" incLanes="1083_0 1083_1" intLanes=":1082_0_0" shape="482.98,834.77 484.79,828.63 482.98,834.77">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="1084" type="priority" x="329.99" y="906.52" incLanes="1085_0 1085_1" intLanes=":1084_0_0" shape="329.99,906.52 335.81,909.19 329.99,906.52">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="113" type="priority" x="130.65" y="375.03" incLanes="-215_0 -215_1 -573_0 114_0" intLanes=":113_0_0 :113_1_0 :113_1_1 :113_10_0 :113_4_0 :113_11_0 :113_12_0 :113_7_0 :113_8_0 :113_9_0" shape="142.65,386.71 146.21,377.79 121.32,368.82 118.50,378.00 120.78,378.97 122.52,380.31 123.72,382.02 124.38,384.11 124.50,386.57 124.08,389.40 133.43,391.54 134.19,389.24 135.25,387.54 136.63,386.43 138.32,385.93 140.33,386.02" radius="8.00">
        <request index="0" response="0000000000" foes="0000000000" cont="0"/>
        <request index="1" response="0000000000" foes="0111100000" cont="0"/>
        <request index="2" response="0000000000" foes="0111100000" cont="0"/>
        <request index="3" response="0100010000" foes="0100010000" cont="1"/>
        <request index="4" response="0000000000" foes="0100001000" cont="0"/>
        <request index="5" response="0000000110" foes="1100000110" cont="1"/>
        <request index="6" response="0000000110" foes="0000000110" cont="1"/>
        <request index="7" response="0000000110" foes="0000000110" cont="0"/>
        <request index="8" response="0000110110" foes="0000111110" cont="0"/>
        <request index="9" response="0000100000" foes="0000100000" cont="0"/>
    </junction>
    <junction id="16" type="priority" x="267.70" y="505.30" incLanes="583_0 583_1 -211_0 17_0" intLanes=":16_0_0 :16_0_1 :16_2_0 :16_3_0 :16_4_0 :16_5_0 :16_5_1 :16_7_0 :16_8_0 :16_9_0 :16_10_0" shape="278.64,510.68 277.42,497.94 274.73,498.03 272.41,497.74 270.45,497.08 268.85,496.04 267.62,494.62 266.75,492.83 260.71,494.93 262.05,498.86 262.94,501.89 263.34,504.48 263.21,507.08 262.52,510.11 261.24,514.03 270.30,517.21 272.15,513.85 273.43,512.61 274.93,511.67 276.67,511.03" radius="6.28">
        <request index="0"  response="00000000000" foes="10001100000" cont="0"/>
        <request index="1"  response="00000000000" foes="10001100000" cont="0"/>
        <request index="2"  response="00000000000" foes="01111100000" cont="0"/>
        <request index="3"  response="01000000000" foes="01000000000" cont="0"/>
        <request index="4"  response="00000000000" foes="00000000000" cont="0"/>
        <request index="5"  response="00000000111" foes="11000000111" cont="0"/>
        <request index="6"  response="00000000111" foes="11000000111" cont="0"/>
        <request index="7"  response="00100000100" foes="00100000100" cont="0"/>
        <request index="8"  response="00000000100" foes="00010000100" cont="0"/>
        <request index="9"  response="00001100100" foes="00001101100" cont="0"/>
        <request index="10" response="00001100011" foes="00001100011" cont="0"/>
    </junction>
    <junction id="2" type="priority" x="235.06" y="703.30" incLanes="-577_0 3_0" intLanes=":2_0_0 :2_0_1 :2_2_0" shape="236.43,712.36 242.03,709.26 240.41,706.30 239.28,704.06 238.50,702.14 237.96,700.14 237.50,697.67 237.01,694.34 227.51,695.71 228.31,699.61 229.40,702.35 230.75,704.44 232.38,706.45 234.27,708.91" radius="8.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="203" type="priority" x="36.33" y="551.39" incLanes="204_0 204_1" intLanes=":203_0_0" shape="36.33,551.39 41.22,555.52 36.33,551.39">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="210" type="priority" x="237.16" y="417.53" incLanes="211_0 -226_0 215_0" intLanes=":210_0_0 :210_1_0 :210_9_0 :210_3_0 :210_10_0 :210_11_0 :210_6_0 :210_7_0 :210_8_0" shape="238.32,430.61 244.37,428.51 243.34,425.05 242.74,421.80 242.55,418.75 242.80,415.90 243.46,413.26 244.54,410.82 236.15,406.16 234.92,407.97 233.52,409.29 231.95,410.13 230.20,410.47 228.28,410.33 226.19,409.71 222.63,418.62 226.78,420.44 230.32,422.33 233.24,424.29 235.55,426.33 237.25,428.43" radius="7.04">
        <request index="0" response="000000000" foes="000000000" cont="0"/>
        <request index="1" response="000000000" foes="010110000" cont="0"/>
        <request index="2" response="010001000" foes="010001000" cont="1"/>
        <request index="3" response="000000000" foes="010000100" cont="0"/>
        <request index="4" response="000000010" foes="110000010" cont="1"/>
        <request index="5" response="000000010" foes="000000010" cont="1"/>
        <request index="6" response="000000000" foes="000000000" cont="0"/>
        <request index="7" response="000011010" foes="000011110" cont="0"/>
        <request index="8" response="000010000" foes="000010000" cont="0"/>
    </junction>
    <junction id="225" type="traffic_light" x="273.56" y="351.93" incLanes="-238_0 -244_0 -244_1 226_0 226_1" intLanes=":225_0_0 :225_1_0 :225_9_0 :225_3_0 :225_4_0 :225_10_0 :225_6_0 :225_7_0 :225_11_0" shape="284.06,356.75 285.02,350.43 281.53,348.81 279.93,347.19 278.42,345.05 276.99,342.37 275.66,339.16 266.66,342.49 267.24,346.27 267.00,348.38 266.42,350.65 265.48,353.06 264.19,355.63 272.58,360.29 275.06,357.73 276.80,356.97 278.88,356.56 281.30,356.48" radius="5.56">
        <request index="0" response="000010000" foes="100010000" cont="0"/>
        <request index="1" response="011010000" foes="011110000" cont="0"/>
        <request index="2" response="010001000" foes="010001000" cont="1"/>
        <request index="3" response="000000000" foes="010000100" cont="0"/>
        <request index="4" response="000000000" foes="110000011" cont="0"/>
        <request index="5" response="001000010" foes="001000010" cont="1"/>
        <request index="6" response="000000000" foes="000100010" cont="0"/>
        <request index="7" response="000011000" foes="000011110" cont="0"/>
        <request index="8" response="000010001" foes="000010001" cont="1"/>
    </junction>
    <junction id="237" type="traffic_light" x="405.94" y="371.96" incLanes="-254_0 -276_0 -276_1 -286_0 238_0" intLanes=":237_0_0 :237_1_0 :237_1_1 :237_18_0 :237_19_0 :237_5_0 :237_6_0 :237_20_0 :237_21_0 :237_9_0 :237_10_0 :237_22_0 :237_23_0 :237_13_0 :237_14_0 :237_14_1 :237_24_0 :237_25_0" shape="409.13,386.56 414.94,383.88 414.18,381.56 414.13,379.44 414.79,377.51 416.15,375.79 418.22,374.26 421.00,372.93 416.33,361.02 414.05,361.69 412.16,361.75 410.68,361.21 409.59,360.06 408.91,358.30 408.62,355.94 399.03,356.25 398.92,359.73 398.35,362.50 397.33,364.56 395.84,365.93 393.90,366.58 391.49,366.54 390.53,372.87 394.72,373.80 398.47,375.28 401.79,377.29 404.67,379.84 407.12,382.93" radius="8.00">
        <request index="0"  response="000000000001000000" foes="100000100001000000" cont="0"/>
        <request index="1"  response="011110000011000000" foes="011111100011000000" cont="0"/>
        <request index="2"  response="011110000011000000" foes="011111100011000000" cont="0"/>
        <request index="3"  response="011100010011000000" foes="011100010111000000" cont="1"/>
        <request index="4"  response="010000010000100000" foes="010000010000100000" cont="1"/>
        <request index="5"  response="000000000000000000" foes="010000010000010000" cont="0"/>
        <request index="6"  response="000000100000001000" foes="110000110000001111" cont="0"/>
        <request index="7"  response="001100100000001000" foes="001101110000001110" cont="1"/>
        <request index="8"  response="001100000000001000" foes="001100000000001000" cont="1"/>
        <request index="9"  response="001100000000000000" foes="001100000000000000" cont="0"/>
        <request index="10" response="011100000011100000" foes="011100000011111000" cont="0"/>
        <request index="11" response="011100000011000111" foes="111100000011000111" cont="1"/>
        <request index="12" response="000000000010000110" foes="000000000010000110" cont="1"/>
        <request index="13" response="000000000000000000" foes="000000000000000110" cont="0"/>
        <request index="14" response="000000100000000000" foes="000000111110001110" cont="0"/>
        <request index="15" response="000000100000001000" foes="000000111110001110" cont="0"/>
        <request index="16" response="000000100001101000" foes="000000110001111110" cont="1"/>
        <request index="17" response="000000100001000001" foes="000000100001000001" cont="1"/>
    </junction>
    <junction id="243" type="priority" x="227.15" y="226.49" incLanes="244_0 -288_0 -294_0 -294_1" intLanes=":243_0_0 :243_0_1 :243_11_0 :243_12_0 :243_4_0 :243_5_0 :243_6_0 :243_7_0 :243_8_0 :243_8_1 :243_13_0" shape="231.85,248.43 240.86,245.10 239.37,240.49 238.64,236.75 238.67,233.86 239.45,231.82 240.98,230.64 243.27,230.32 243.64,220.73 239.55,220.39 235.94,219.71 232.80,218.68 230.13,217.32 227.94,215.61 226.23,213.56 215.58,220.66 219.49,226.32 222.52,230.46 224.97,233.91 227.14,237.50 229.33,242.06" radius="8.00">
        <request index="0"  response="00000000000" foes="10000100000" cont="0"/>
        <request index="1"  response="00000000000" foes="10000100000" cont="0"/>
        <request index="2"  response="01100000000" foes="01101100000" cont="1"/>
        <request index="3"  response="01100000000" foes="01100000000" cont="1"/>
        <request index="4"  response="01100000000" foes="01100000000" cont="0"/>
        <request index="5"  response="01100000111" foes="11100000111" cont="0"/>
        <request index="6"  response="00000000100" foes="00000000100" cont="0"/>
        <request index="7"  response="00000000000" foes="00000000000" cont="0"/>
        <request index="8"  response="00000000000" foes="00000111100" cont="0"/>
        <request index="9"  response="00000000000" foes="00000111100" cont="0"/>
        <request index="10" response="00000100011" foes="00000100011" cont="1"/>
    </junction>
    <junction id="253" type="traffic_light" x="455.54" y="479.83" incLanes="-410_0 -410_1 254_0 -440_0 -440_1 -404_0" intLanes=":253_0_0 :253_1_0 :253_1_1 :253_18_0 :253_19_0 :253_5_0 :253_6_0 :253_20_0 :253_21_0 :253_9_0 :253_10_0 :253_10_1 :253_22_0 :253_23_0 :253_14_0 :253_15_0 :253_24_0 :253_25_0" shape="467.56,482.54 463.49,470.41 461.06,470.95 458.84,470.88 456.82,470.20 455.01,468.90 453.40,466.99 452.00,464.47 446.18,467.14 446.97,469.40 447.09,471.35 446.54,472.98 445.34,474.28 443.48,475.27 440.95,475.95 443.21,488.55 445.58,488.33 447.44,488.64 448.79,489.46 449.63,490.80 449.96,492.65 449.77,495.02 456.09,496.07 456.88,492.85 458.12,490.02 459.81,487.57 461.94,485.51 464.53,483.83" radius="8.00">
        <request index="0"  response="000000000000000000" foes="100001000001000000" cont="0"/>
        <request index="1"  response="010000000000000000" foes="011111000011000000" cont="0"/>
        <request index="2"  response="010000000010000000" foes="011111000011000000" cont="0"/>
        <request index="3"  response="010000111010000000" foes="011000111111000000" cont="1"/>
        <request index="4"  response="010000110000000000" foes="010000110000000000" cont="1"/>
        <request index="5"  response="000000110000000000" foes="000000110000000000" cont="0"/>
        <request index="6"  response="000001110000001111" foes="110001110000001111" cont="0"/>
        <request index="7"  response="001001110000001110" foes="001011110000001110" cont="1"/>
        <request index="8"  response="001000001000001000" foes="001000001000001000" cont="1"/>
        <request index="9"  response="000000000000000000" foes="001000000100001000" cont="0"/>
        <request index="10" response="000000000010000000" foes="011000000011111000" cont="0"/>
        <request index="11" response="010000000010000000" foes="011000000011111000" cont="0"/>
        <request index="12" response="010000000010000111" foes="111000000011000111" cont="1"/>
        <request index="13" response="000000000010000110" foes="000000000010000110" cont="1"/>
        <request index="14" response="000000000000000110" foes="000000000000000110" cont="0"/>
        <request index="15" response="000001111000001110" foes="000001111110001110" cont="0"/>
        <request index="16" response="000001110001001110" foes="000001110001011110" cont="1"/>
        <request index="17" response="000001000001000001" foes="000001000001000001" cont="1"/>
    </junction>
    <junction id="275" type="traffic_light" x="489.12" y="339.37" incLanes="581_0 581_1 -602_0 -602_1 276_0 276_1" intLanes=":275_0_0 :275_1_0 :275_10_0 :275_3_0 :275_4_0 :275_4_1 :275_11_0 :275_7_0 :275_12_0 :275_13_0" shape="488.51,354.99 500.39,350.21 499.22,346.70 498.56,343.22 498.40,339.79 498.75,336.38 499.61,333.02 500.97,329.69 492.35,325.48 489.95,329.74 487.60,332.54 485.05,334.34 482.02,335.64 478.26,336.90 473.51,338.61 478.17,350.53 480.51,349.85 482.60,349.74 484.45,350.20 486.05,351.23 487.40,352.83" radius="7.92">
        <request index="0" response="0000110000" foes="0000110000" cont="0"/>
        <request index="1" response="0110110000" foes="0111110000" cont="0"/>
        <request index="2" response="0100000000" foes="0100000000" cont="1"/>
        <request index="3" response="0000000000" foes="0000000000" cont="0"/>
        <request index="4" response="0000000000" foes="1100000011" cont="0"/>
        <request index="5" response="0000000000" foes="1100000011" cont="0"/>
        <request index="6" response="0010000010" foes="0010000010" cont="1"/>
        <request index="7" response="0000000000" foes="0001000010" cont="0"/>
        <request index="8" response="0000110000" foes="0000110110" cont="1"/>
        <request index="9" response="0000110000" foes="0000110000" cont="1"/>
    </junction>
    <junction id="285" type="priority" x="402.50" y="266.20" incLanes="286_0 286_1" intLanes=":285_0_0" shape="402.50,266.20 396.10,266.41 402.50,266.20">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="287" type="priority" x="363.29" y="231.78" incLanes="-464_0 -444_0 288_0 288_1" intLanes=":287_0_0 :287_10_0 :287_11_0 :287_3_0 :287_4_0 :287_5_0 :287_6_0 :287_7_0 :287_7_1 :287_12_0" shape="374.12,238.83 377.20,229.73 375.00,228.76 373.43,227.54 372.51,226.07 372.23,224.37 372.60,222.42 373.60,220.23 365.28,215.45 363.34,218.43 361.27,220.85 359.07,222.71 356.74,224.01 354.27,224.75 351.67,224.92 351.30,234.52 356.26,234.73 359.93,235.01 362.94,235.44 365.90,236.15 369.42,237.25" radius="8.00">
        <request index="0" response="0000000000" foes="1000010000" cont="0"/>
        <request index="1" response="0110000000" foes="0110110000" cont="1"/>
        <request index="2" response="0110000000" foes="0110000000" cont="1"/>
        <request index="3" response="0110000000" foes="0110000000" cont="0"/>
        <request index="4" response="0110000011" foes="1110000011" cont="0"/>
        <request index="5" response="0000000010" foes="0000000010" cont="0"/>
        <request index="6" response="0000000000" foes="0000000000" cont="0"/>
        <request index="7" response="0000000000" foes="0000011110" cont="0"/>
        <request index="8" response="0000000000" foes="0000011110" cont="0"/>
        <request index="9" response="0000010001" foes="0000010001" cont="1"/>
    </junction>
    <junction id="293" type="priority" x="173.31" y="145.70" incLanes="294_0 294_1 -725_0 -719_0" intLanes=":293_0_0 :293_1_0 :293_2_0 :293_3_0 :293_4_0 :293_5_0 :293_6_0 :293_6_1 :293_8_0 :293_9_0" shape="174.66,159.27 185.31,152.17 184.16,150.04 183.64,148.07 183.78,146.29 184.55,144.67 185.97,143.22 188.04,141.95 183.76,133.35 178.15,136.42 174.25,139.09 171.26,141.64 168.36,144.36 164.75,147.52 159.62,151.39 163.29,156.63 165.43,155.43 167.47,154.88 169.41,154.99 171.26,155.76 173.01,157.19" radius="8.00">
        <request index="0" response="0000000000" foes="1000010000" cont="0"/>
        <request index="1" response="0000000000" foes="0111110000" cont="0"/>
        <request index="2" response="0100000000" foes="0100000000" cont="0"/>
        <request index="3" response="0000000000" foes="0000000000" cont="0"/>
        <request index="4" response="0000000011" foes="1100000011" cont="0"/>
        <request index="5" response="0011000010" foes="0011000010" cont="0"/>
        <request index="6" response="0000000010" foes="0000100010" cont="0"/>
        <request index="7" response="0000000010" foes="0000100010" cont="0"/>
        <request index="8" response="0000010010" foes="0000010110" cont="0"/>
        <request index="9" response="0000010001" foes="0000010001" cont="0"/>
    </junction>
    <junction id="4" type="priority" x="138.87" y="663.57" incLanes="5_0" intLanes=":4_0_0" shape="138.87,663.57 140.08,666.53 138.87,663.57">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="403" type="priority" x="442.86" y="556.21" incLanes="404_0 742_0" intLanes=":403_0_0 :403_0_1 :403_2_0" shape="447.07,550.40 440.75,549.35 439.86,552.05 439.12,553.16 438.18,554.10 437.05,554.89 435.72,555.51 439.15,564.48 441.03,563.46 442.68,561.90 444.11,559.82 445.32,557.21 446.30,554.07" radius="4.59">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="409" type="priority" x="534.96" y="453.15" incLanes="-581_0 -581_1 410_0 410_1" intLanes=":409_0_0 :409_0_1 :409_2_0 :409_2_1" shape="538.36,444.46 526.49,449.24 530.56,461.38 534.35,459.71 537.15,457.58 538.95,454.99 539.75,451.94 539.55,448.43" radius="8.00">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="439" type="traffic_light" x="366.07" y="495.89" incLanes="440_0 440_1 -583_0 -583_1 -591_0 -591_1" intLanes=":439_0_0 :439_1_0 :439_1_1 :439_11_0 :439_4_0 :439_4_1 :439_12_0 :439_13_0 :439_8_0 :439_9_0 :439_14_0" shape="376.36,500.55 374.10,487.95 349.47,491.05 350.69,503.79 353.10,503.78 355.00,504.25 356.40,505.20 357.30,506.64 357.70,508.56 357.59,510.96 367.11,512.23 367.75,509.05 368.75,506.37 370.11,504.17 371.83,502.47 373.91,501.26" radius="8.00">
        <request index="0"  response="00000000000" foes="10001000000" cont="0"/>
        <request index="1"  response="00000000000" foes="01111000000" cont="0"/>
        <request index="2"  response="00000000000" foes="01111000000" cont="0"/>
        <request index="3"  response="01000110000" foes="01000110000" cont="1"/>
        <request index="4"  response="00000000000" foes="01000001000" cont="0"/>
        <request index="5"  response="00000000000" foes="01000001000" cont="0"/>
        <request index="6"  response="00000000111" foes="11000000111" cont="1"/>
        <request index="7"  response="00000000110" foes="00000000110" cont="1"/>
        <request index="8"  response="00000000110" foes="00000000110" cont="0"/>
        <request index="9"  response="00001110110" foes="00001111110" cont="0"/>
        <request index="10" response="00001000001" foes="00001000001" cont="1"/>
    </junction>
    <junction id="443" type="traffic_light" x="414.29" y="142.85" incLanes="-706_0 -706_1 -714_0 -714_1 444_0 444_1" intLanes=":443_0_0 :443_11_0 :443_12_0 :443_3_0 :443_3_1 :443_5_0 :443_13_0 :443_7_0 :443_8_0 :443_8_1 :443_14_0" shape="427.21,142.81 420.83,131.71 418.84,132.62 416.83,133.06 414.80,133.03 412.76,132.53 410.70,131.57 408.62,130.14 400.64,140.15 402.16,141.66 403.15,143.36 403.60,145.22 403.51,147.26 402.89,149.48 401.74,151.88 410.06,156.65 412.57,152.69 414.82,150.04 417.11,148.21 419.73,146.71 423.00,145.08" radius="6.86">
        <request index="0"  response="00000000000" foes="10000100000" cont="0"/>
        <request index="1"  response="01100000000" foes="01101100000" cont="1"/>
        <request index="2"  response="01100011000" foes="01100011000" cont="1"/>
        <request index="3"  response="01100000000" foes="01100000100" cont="0"/>
        <request index="4"  response="01100000000" foes="01100000100" cont="0"/>
        <request index="5"  response="01100000011" foes="11100000011" cont="0"/>
        <request index="6"  response="00000000010" foes="00000000010" cont="1"/>
        <request index="7"  response="00000000000" foes="00000000000" cont="0"/>
        <request index="8"  response="00000000000" foes="00000111110" cont="0"/>
        <request index="9"  response="00000000000" foes="00000111110" cont="0"/>
        <request index="10" response="00000100001" foes="00000100001" cont="1"/>
    </junction>
    <junction id="463" type="priority" x="479.22" y="271.03" incLanes="464_0 464_1" intLanes=":463_0_0" shape="479.22,271.03 481.27,264.97 479.22,271.03">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="570" type="priority" x="0.00" y="334.93" incLanes="571_0 573_0 573_1 -726_0" intLanes=":570_0_0 :570_1_0 :570_2_0 :570_3_0 :570_4_0 :570_5_0 :570_6_0 :570_7_0 :570_8_0" shape="-2.11,351.18 4.27,350.75 4.32,348.38 4.82,346.58 5.78,345.35 7.19,344.70 9.06,344.62 11.38,345.12 14.20,335.94 11.40,334.85 9.34,333.54 8.02,332.00 7.45,330.22 7.61,328.22 8.52,326.00 2.90,322.93 0.07,328.41 -1.67,332.67 -2.54,336.41 -2.77,340.30 -2.55,345.00" radius="8.00">
        <request index="0" response="000010000" foes="100010000" cont="0"/>
        <request index="1" response="011010000" foes="011110000" cont="0"/>
        <request index="2" response="010001000" foes="010001000" cont="0"/>
        <request index="3" response="000000000" foes="010000100" cont="0"/>
        <request index="4" response="000000000" foes="110000011" cont="0"/>
        <request index="5" response="001000010" foes="001000010" cont="0"/>
        <request index="6" response="000000000" foes="000100010" cont="0"/>
        <request index="7" response="000011000" foes="000011110" cont="0"/>
        <request index="8" response="000010001" foes="000010001" cont="0"/>
    </junction>
    <junction id="576" type="priority" x="291.34" y="804.70" incLanes="-731_0 577_0 -737_0" intLanes=":576_0_0 :576_9_0 :576_10_0 :576_3_0 :576_4_0 :576_5_0 :576_6_0 :576_7_0 :576_11_0" shape="298.54,807.80 298.41,798.20 296.20,798.09 294.23,797.69 292.49,797.01 290.97,796.04 289.69,794.79 288.64,793.25 283.05,796.35 284.28,798.88 285.04,801.20 285.35,803.33 285.20,805.25 284.58,806.97 283.51,808.48 288.22,812.82 289.77,811.31 291.38,810.07 293.07,809.10 294.82,808.39 296.65,807.96" radius="5.78">
        <request index="0" response="000000000" foes="100010000" cont="0"/>
        <request index="1" response="011000000" foes="011110000" cont="1"/>
        <request index="2" response="010000000" foes="010000000" cont="1"/>
        <request index="3" response="000000000" foes="000000000" cont="0"/>
        <request index="4" response="010000011" foes="110000011" cont="0"/>
        <request index="5" response="001000010" foes="001000010" cont="0"/>
        <request index="6" response="000000000" foes="000100010" cont="0"/>
        <request index="7" response="000000000" foes="000010110" cont="0"/>
        <request index="8" response="000010001" foes="000010001" cont="1"/>
    </junction>
    <junction id="590" type="traffic_light" x="353.39" y="590.43" incLanes="-742_0 -742_1 591_0 -754_0 -754_1" intLanes=":590_0_0 :590_1_0 :590_10_0 :590_3_0 :590_4_0 :590_11_0 :590_6_0 :590_6_1 :590_12_0 :590_13_0" shape="368.18,591.63 364.75,582.66 362.50,583.31 360.72,583.37 359.41,582.82 358.58,581.68 358.22,579.93 358.34,577.59 348.83,576.31 345.86,603.40 355.43,604.21 355.97,601.65 357.15,599.27 358.96,597.08 361.40,595.08 364.47,593.26" radius="8.00">
        <request index="0" response="0000010000" foes="1000010000" cont="0"/>
        <request index="1" response="0111010000" foes="0111110000" cont="0"/>
        <request index="2" response="0100001000" foes="0100001000" cont="1"/>
        <request index="3" response="0000000000" foes="0100000100" cont="0"/>
        <request index="4" response="0000000000" foes="1100000011" cont="0"/>
        <request index="5" response="0011000010" foes="0011000010" cont="1"/>
        <request index="6" response="0000000000" foes="0000100010" cont="0"/>
        <request index="7" response="0000000000" foes="0000100010" cont="0"/>
        <request index="8" response="0000011000" foes="0000011110" cont="1"/>
        <request index="9" response="0000010001" foes="0000010001" cont="1"/>
    </junction>
    <junction id="601" type="priority" x="543.60" y="227.91" incLanes="-858_0 -862_0 602_0" intLanes=":601_0_0 :601_1_0 :601_2_0 :601_3_0 :601_4_0 :601_10_0 :601_6_0 :601_6_1 :601_11_0 :601_12_0" shape="551.41,242.93 556.43,238.96 553.79,235.29 551.86,231.86 550.64,228.68 550.14,225.74 550.35,223.04 551.28,220.58 542.87,215.95 540.51,220.75 539.18,224.48 538.39,227.69 537.64,230.92 536.44,234.72 534.31,239.63 542.93,243.85 544.15,241.83 545.44,240.55 546.81,240.02 548.26,240.25 549.80,241.21" radius="8.00">
        <request index="0" response="0000000000" foes="0000000000" cont="0"/>
        <request index="1" response="0111010000" foes="0111110000" cont="0"/>
        <request index="2" response="0100001000" foes="0100001000" cont="0"/>
        <request index="3" response="0000000000" foes="0100000100" cont="0"/>
        <request index="4" response="0000000000" foes="1100000010" cont="0"/>
        <request index="5" response="0011000010" foes="0011000010" cont="1"/>
        <request index="6" response="0000000000" foes="0000100010" cont="0"/>
        <request index="7" response="0000000000" foes="0000100010" cont="0"/>
        <request index="8" response="0000011000" foes="0000011110" cont="1"/>
        <request index="9" response="0000010000" foes="0000010000" cont="1"/>
    </junction>
    <junction id="70" type="priority" x="152.99" y="558.90" incLanes="71_0 71_1 -88_0 -88_1" intLanes=":70_0_0 :70_1_0 :70_1_1" shape="155.10,569.92 164.05,560.77 161.66,558.40 159.94,556.58 158.65,554.95 157.57,553.18 156.45,550.94 155.06,547.87 146.30,551.80 147.88,555.85 148.81,559.02 149.55,561.67 150.54,564.13 152.24,566.77" radius="8.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="705" type="priority" x="524.28" y="79.64" incLanes="706_0 706_1" intLanes=":705_0_0" shape="524.28,79.64 521.09,74.09 524.28,79.64">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="713" type="traffic_light" x="359.56" y="99.21" incLanes="714_0 714_1 -973_0 -973_1 -965_0" intLanes=":713_0_0 :713_1_0 :713_1_1 :713_11_0 :713_4_0 :713_4_1 :713_12_0 :713_13_0 :713_8_0 :713_9_0 :713_14_0" shape="359.63,107.45 367.61,97.44 364.76,94.97 362.90,92.90 361.65,90.94 360.60,88.80 359.38,86.18 357.60,82.80 346.47,89.13 347.46,91.26 347.78,93.00 347.43,94.36 346.43,95.34 344.76,95.94 342.42,96.15 342.47,102.55 346.36,102.50 349.34,102.55 351.78,102.89 354.06,103.69 356.55,105.15" radius="8.00">
        <request index="0"  response="00000000000" foes="10001000000" cont="0"/>
        <request index="1"  response="00000000000" foes="01111000000" cont="0"/>
        <request index="2"  response="00000000000" foes="01111000000" cont="0"/>
        <request index="3"  response="01000110000" foes="01000110000" cont="1"/>
        <request index="4"  response="00000000000" foes="01000001000" cont="0"/>
        <request index="5"  response="00000000000" foes="01000001000" cont="0"/>
        <request index="6"  response="00000000111" foes="11000000111" cont="1"/>
        <request index="7"  response="00000000110" foes="00000000110" cont="1"/>
        <request index="8"  response="00000000110" foes="00000000110" cont="0"/>
        <request index="9"  response="00001110110" foes="00001111110" cont="0"/>
        <request index="10" response="00001000001" foes="00001000001" cont="1"/>
    </junction>
    <junction id="718" type="priority" x="59.77" y="225.32" incLanes="719_0 726_0" intLanes=":718_0_0 :718_1_0" shape="62.22,227.51 58.55,222.27 57.67,222.92 57.39,223.19 57.15,223.50 56.91,223.90 56.60,224.45" radius="1.87">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="724" type="priority" x="265.26" y="99.97" incLanes="965_0 725_0 725_1" intLanes=":724_0_0 :724_1_0" shape="274.02,103.10 273.97,96.70 269.77,96.53 263.90,95.82 261.32,95.85 258.37,96.53 254.59,98.13 258.86,106.73 261.87,105.26 264.16,104.26 266.14,103.63 268.18,103.30 270.68,103.15" radius="8.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="730" type="traffic_light" x="377.19" y="803.53" incLanes="-1083_0 -1083_1 731_0 731_1 -1085_0 -1085_1" intLanes=":730_0_0 :730_1_0 :730_11_0 :730_3_0 :730_3_1 :730_12_0 :730_13_0 :730_7_0 :730_8_0 :730_8_1 :730_14_0" shape="388.37,813.50 391.99,801.23 385.48,799.37 380.59,798.18 376.49,797.53 372.33,797.27 367.28,797.26 360.50,797.36 360.63,806.96 362.98,807.12 364.70,807.70 365.80,808.69 366.26,810.09 366.09,811.90 365.30,814.12 376.93,819.45 378.30,817.01 379.88,815.14 381.67,813.86 383.69,813.16 385.92,813.04" radius="8.00">
        <request index="0"  response="00000000000" foes="00000000000" cont="0"/>
        <request index="1"  response="00000000000" foes="01111100000" cont="0"/>
        <request index="2"  response="01100011000" foes="01100011000" cont="1"/>
        <request index="3"  response="00000000000" foes="01100000100" cont="0"/>
        <request index="4"  response="00000000000" foes="01100000100" cont="0"/>
        <request index="5"  response="00000000010" foes="11100000010" cont="1"/>
        <request index="6"  response="00010000010" foes="00010000010" cont="1"/>
        <request index="7"  response="00000000010" foes="00001000010" cont="0"/>
        <request index="8"  response="00000111010" foes="00000111110" cont="0"/>
        <request index="9"  response="00000111010" foes="00000111110" cont="0"/>
        <request index="10" response="00000100000" foes="00000100000" cont="1"/>
    </junction>
    <junction id="736" type="priority" x="237.96" y="862.70" incLanes="737_0" intLanes=":736_0_0" shape="237.96,862.70 240.31,864.87 237.96,862.70">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="753" type="priority" x="347.00" y="665.64" incLanes="754_0" intLanes=":753_0_0" shape="347.00,665.64 350.19,665.91 347.00,665.64">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="857" type="priority" x="598.13" y="296.77" incLanes="858_0" intLanes=":857_0_0" shape="598.13,296.77 600.64,294.78 598.13,296.77">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="861" type="priority" x="588.26" y="146.69" incLanes="862_0 862_1" intLanes=":861_0_0" shape="588.26,146.69 582.65,143.61 588.26,146.69">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="87" type="traffic_light" x="110.33" y="463.76" incLanes="88_0 -96_0 -96_1 -114_0 -114_1 -94_0 -204_0 -204_1" intLanes=":87_0_0 :87_1_0 :87_2_0 :87_3_0 :87_27_0 :87_5_0 :87_6_0 :87_7_0 :87_28_0 :87_29_0 :87_10_0 :87_11_0 :87_12_0 :87_12_1 :87_30_0 :87_31_0 :87_16_0 :87_17_0 :87_17_1 :87_32_0 :87_33_0 :87_34_0 :87_22_0 :87_23_0 :87_35_0 :87_36_0 :87_37_0" shape="114.22,480.25 122.98,476.32 122.16,473.81 122.09,471.61 122.79,469.74 124.25,468.19 126.46,466.96 129.43,466.05 126.64,453.55 124.30,453.87 122.50,453.66 121.23,452.91 120.49,451.64 120.29,449.84 120.62,447.50 111.26,445.36 109.96,449.55 108.19,452.72 105.97,454.86 103.29,455.98 100.15,456.08 96.56,455.15 94.30,461.13 96.43,462.19 97.82,463.46 98.47,464.96 98.38,466.69 97.56,468.63 96.00,470.81 105.78,479.06 107.45,477.40 109.01,476.48 110.47,476.30 111.83,476.88 113.07,478.19" radius="8.00">
        <request index="0"  response="000000000000011000001000000" foes="000000000000011000001000000" cont="0"/>
        <request index="1"  response="011110100000111000001000000" foes="011111100000111000011000000" cont="0"/>
        <request index="2"  response="011100011100111000100000000" foes="011100011111111000111000000" cont="0"/>
        <request index="3"  response="011000011100000100101000000" foes="011000011100000101111000000" cont="0"/>
        <request index="4"  response="010000010000000000000000000" foes="010000010000000000000000000" cont="1"/>
        <request index="5"  response="000000000000000100000000000" foes="000000000000000100000000000" cont="0"/>
        <request index="6"  response="010000000000011100000000100" foes="010000010000011100000001111" cont="0"/>
        <request index="7"  response="001110000000111100000001110" foes="001111110000111100000001110" cont="0"/>
        <request index="8"  response="001100001110111100000001100" foes="001100001111111100000001100" cont="1"/>
        <request index="9"  response="001000001100000000000001000" foes="001000001100000000000001000" cont="1"/>
        <request index="10" response="000000000000000000000000000" foes="000000001100000000000000000" cont="0"/>
        <request index="11" response="000000000000000000100000000" foes="001000001100000000111101000" cont="0"/>
        <request index="12" response="000000010000000000100000000" foes="111000111100000000111000111" cont="0"/>
        <request index="13" response="000000110000000000100000000" foes="111000111100000000111000111" cont="0"/>
        <request index="14" response="000110110000000000100000000" foes="000111111100000000110000110" cont="1"/>
        <request index="15" response="000100000010000000100000100" foes="000100000010000000100000100" cont="1"/>
        <request index="16" response="000100000000000000000000100" foes="000100000001000000100000100" cont="0"/>
        <request index="17" response="001100000000111110000000000" foes="001100000000111111100001100" cont="0"/>
        <request index="18" response="001100000000111110000000000" foes="001100000000111111100001100" cont="0"/>
        <request index="19" response="011100000000111000011000100" foes="011100000000111000011011100" cont="1"/>
        <request index="20" response="011100000000111000010000010" foes="111100000000111000010000010" cont="1"/>
        <request index="21" response="000010000000100000010000010" foes="000010000000100000010000010" cont="1"/>
        <request index="22" response="000000000000000000000000000" foes="000001000000100000010000010" cont="0"/>
        <request index="23" response="000000110000000000100000000" foes="000000111111100000110000110" cont="0"/>
        <request index="24" response="000000110000011100100000000" foes="000000111100011101110001110" cont="1"/>
        <request index="25" response="000000110000011000000000000" foes="000000110000011000001011110" cont="1"/>
        <request index="26" response="000000100000011000000000000" foes="000000100000011000000000000" cont="1"/>
    </junction>
    <junction id="93" type="priority" x="6.03" y="424.41" incLanes="94_0 -571_0" intLanes=":93_0_0 :93_1_0" shape="6.83,428.13 9.08,422.14 2.70,422.57 3.28,425.01 3.87,426.01 4.66,426.87 5.64,427.57" radius="5.14">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="95" type="priority" x="237.98" y="435.21" incLanes="96_0 96_1" intLanes=":95_0_0" shape="237.98,435.21 236.58,428.96 237.98,435.21">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="972" type="priority" x="303.19" y="0.00" incLanes="973_0 973_1" intLanes=":972_0_0" shape="303.19,-0.00 297.63,3.16 303.19,-0.00">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>

    <junction id=":1_16_0" type="internal" x="225.64" y="643.21" incLanes=":1_3_0 -17_0 -5_0 -71_0" intLanes=":1_4_0 :1_9_0 :1_14_0"/>
    <junction id=":1_17_0" type="internal" x="230.21" y="614.50" incLanes=":1_7_0 -3_0 -5_0 -71_0" intLanes=":1_2_0 :1_8_0 :1_13_0"/>
    <junction id=":1_18_0" type="internal" x="215.13" y="619.70" incLanes=":1_11_0 -17_1 -3_0 -5_0" intLanes=":1_1_0 :1_6_0 :1_12_0"/>
    <junction id=":1_19_0" type="internal" x="210.02" y="633.71" incLanes=":1_15_0 -17_1 -3_0 -71_1" intLanes=":1_0_0 :1_5_0 :1_10_0"/>
    <junction id=":113_10_0" type="internal" x="143.61" y="381.06" incLanes=":113_3_0 -573_0 114_0" intLanes=":113_4_0 :113_8_0"/>
    <junction id=":113_11_0" type="internal" x="125.19" y="372.66" incLanes=":113_5_0 -215_0 -215_1" intLanes=":113_0_0 :113_1_0 :113_1_1 :113_8_0 :113_9_0"/>
    <junction id=":113_12_0" type="internal" x="121.76" y="371.47" incLanes=":113_6_0 -215_0 -215_1 114_0" intLanes=":113_1_0 :113_1_1 :113_7_0"/>
    <junction id=":210_9_0" type="internal" x="240.20" y="428.69" incLanes=":210_2_0 -226_0 215_0" intLanes=":210_3_0 :210_7_0"/>
    <junction id=":210_10_0" type="internal" x="241.64" y="411.87" incLanes=":210_4_0 211_0" intLanes=":210_0_0 :210_1_0 :210_7_0 :210_8_0"/>
    <junction id=":210_11_0" type="internal" x="241.97" y="410.64" incLanes=":210_5_0 211_0 215_0" intLanes=":210_1_0 :210_6_0"/>
    <junction id=":225_9_0" type="internal" x="283.23" y="354.20" incLanes=":225_2_0 -244_0 226_1" intLanes=":225_3_0 :225_7_0"/>
    <junction id=":225_10_0" type="internal" x="270.82" y="342.23" incLanes=":225_5_0 -238_0 226_0" intLanes=":225_1_0 :225_6_0"/>
    <junction id=":225_11_0" type="internal" x="269.67" y="357.30" incLanes=":225_8_0 -238_0 -244_0" intLanes=":225_0_0 :225_4_0"/>
    <junction id=":237_18_0" type="internal" x="408.65" y="377.55" incLanes=":237_3_0 -286_0" intLanes=":237_6_0 :237_7_0 :237_8_0 :237_9_0 :237_10_0 :237_14_0 :237_14_1 :237_16_0"/>
    <junction id=":237_19_0" type="internal" x="410.81" y="384.46" incLanes=":237_4_0 -276_0 -286_0 238_0" intLanes=":237_5_0 :237_10_0 :237_16_0"/>
    <junction id=":237_20_0" type="internal" x="412.43" y="369.77" incLanes=":237_7_0 238_0" intLanes=":237_1_0 :237_1_1 :237_3_0 :237_10_0 :237_11_0 :237_12_0 :237_13_0 :237_14_0 :237_14_1"/>
    <junction id=":237_21_0" type="internal" x="417.84" y="368.16" incLanes=":237_8_0 -254_0 -286_0 238_0" intLanes=":237_3_0 :237_9_0 :237_14_0 :237_14_1"/>
    <junction id=":237_22_0" type="internal" x="406.67" y="359.34" incLanes=":237_11_0 -254_0" intLanes=":237_0_0 :237_1_0 :237_1_1 :237_6_0 :237_7_0 :237_14_0 :237_14_1 :237_16_0 :237_17_0"/>
    <junction id=":237_23_0" type="internal" x="406.26" y="357.22" incLanes=":237_12_0 -254_0 -276_1 238_0" intLanes=":237_1_0 :237_1_1 :237_7_0 :237_13_0"/>
    <junction id=":237_24_0" type="internal" x="397.61" y="369.79" incLanes=":237_16_0 -276_0" intLanes=":237_1_0 :237_1_1 :237_3_0 :237_4_0 :237_5_0 :237_6_0 :237_10_0 :237_11_0"/>
    <junction id=":237_25_0" type="internal" x="392.32" y="369.09" incLanes=":237_17_0 -254_0 -276_0 -286_0" intLanes=":237_0_0 :237_6_0 :237_11_0"/>
    <junction id=":243_11_0" type="internal" x="231.75" y="241.70" incLanes=":243_2_0 -294_0 -294_1" intLanes=":243_5_0 :243_6_0 :243_7_0 :243_8_0 :243_8_1"/>
    <junction id=":243_12_0" type="internal" x="233.69" y="246.47" incLanes=":243_3_0 -288_0 -294_0 -294_1" intLanes=":243_4_0 :243_8_0 :243_8_1"/>
    <junction id=":243_13_0" type="internal" x="222.23" y="217.67" incLanes=":243_10_0 -288_0 244_0" intLanes=":243_0_0 :243_0_1 :243_5_0"/>
    <junction id=":253_18_0" type="internal" x="462.03" y="478.52" incLanes=":253_3_0 -440_0 -440_1" intLanes=":253_6_0 :253_7_0 :253_8_0 :253_9_0 :253_10_0 :253_10_1 :253_15_0 :253_16_0"/>
    <junction id=":253_19_0" type="internal" x="464.64" y="477.62" incLanes=":253_4_0 -404_0 -440_0 -440_1 254_0" intLanes=":253_5_0 :253_10_0 :253_10_1 :253_16_0"/>
    <junction id=":253_20_0" type="internal" x="452.38" y="475.73" incLanes=":253_7_0 -404_0" intLanes=":253_1_0 :253_1_1 :253_3_0 :253_10_0 :253_10_1 :253_12_0 :253_13_0 :253_14_0 :253_15_0"/>
    <junction id=":253_21_0" type="internal" x="450.32" y="466.56" incLanes=":253_8_0 -404_0 -410_1 -440_0" intLanes=":253_3_0 :253_9_0 :253_15_0"/>
    <junction id=":253_22_0" type="internal" x="446.09" y="480.60" incLanes=":253_12_0 -410_0 -410_1" intLanes=":253_0_0 :253_1_0 :253_1_1 :253_6_0 :253_7_0 :253_15_0 :253_16_0 :253_17_0"/>
    <junction id=":253_23_0" type="internal" x="443.12" y="481.25" incLanes=":253_13_0 -404_0 -410_0 -410_1 254_0" intLanes=":253_1_0 :253_1_1 :253_7_0 :253_14_0"/>
    <junction id=":253_24_0" type="internal" x="452.05" y="492.53" incLanes=":253_16_0 254_0" intLanes=":253_1_0 :253_1_1 :253_3_0 :253_4_0 :253_5_0 :253_6_0 :253_10_0 :253_10_1 :253_12_0"/>
    <junction id=":253_25_0" type="internal" x="452.23" y="494.35" incLanes=":253_17_0 -410_0 -440_1 254_0" intLanes=":253_0_0 :253_6_0 :253_12_0"/>
    <junction id=":275_10_0" type="internal" x="493.85" y="351.12" incLanes=":275_2_0 -602_0 276_1" intLanes=":275_3_0 :275_8_0"/>
    <junction id=":275_11_0" type="internal" x="495.42" y="328.31" incLanes=":275_6_0 276_0 581_1" intLanes=":275_1_0 :275_7_0"/>
    <junction id=":275_12_0" type="internal" x="478.39" y="342.34" incLanes=":275_8_0 -602_0 -602_1" intLanes=":275_1_0 :275_2_0 :275_3_0 :275_4_0 :275_4_1"/>
    <junction id=":275_13_0" type="internal" x="476.67" y="343.39" incLanes=":275_9_0 -602_0 -602_1 581_0" intLanes=":275_0_0 :275_4_0 :275_4_1"/>
    <junction id=":287_10_0" type="internal" x="371.31" y="235.51" incLanes=":287_1_0 288_0 288_1" intLanes=":287_4_0 :287_5_0 :287_6_0 :287_7_0 :287_7_1"/>
    <junction id=":287_11_0" type="internal" x="373.76" y="236.17" incLanes=":287_2_0 -444_0 288_0 288_1" intLanes=":287_3_0 :287_7_0 :287_7_1"/>
    <junction id=":287_12_0" type="internal" x="352.65" y="230.57" incLanes=":287_9_0 -444_0 -464_0" intLanes=":287_0_0 :287_4_0"/>
    <junction id=":439_11_0" type="internal" x="374.19" y="495.25" incLanes=":439_3_0 -583_0 -583_1 -591_1" intLanes=":439_4_0 :439_4_1 :439_9_0"/>
    <junction id=":439_12_0" type="internal" x="354.06" y="496.02" incLanes=":439_6_0 440_0 440_1" intLanes=":439_0_0 :439_1_0 :439_1_1 :439_9_0 :439_10_0"/>
    <junction id=":439_13_0" type="internal" x="351.20" y="496.51" incLanes=":439_7_0 -591_0 440_0 440_1" intLanes=":439_1_0 :439_1_1 :439_8_0"/>
    <junction id=":439_14_0" type="internal" x="363.30" y="510.51" incLanes=":439_10_0 -583_1 440_0" intLanes=":439_0_0 :439_6_0"/>
    <junction id=":443_11_0" type="internal" x="421.50" y="139.99" incLanes=":443_1_0 444_0 444_1" intLanes=":443_5_0 :443_6_0 :443_7_0 :443_8_0 :443_8_1"/>
    <junction id=":443_12_0" type="internal" x="423.37" y="138.55" incLanes=":443_2_0 -714_0 -714_1 444_0 444_1" intLanes=":443_3_0 :443_3_1 :443_8_0 :443_8_1"/>
    <junction id=":443_13_0" type="internal" x="405.88" y="136.14" incLanes=":443_6_0 -706_1 444_0" intLanes=":443_1_0 :443_7_0"/>
    <junction id=":443_14_0" type="internal" x="407.19" y="153.62" incLanes=":443_10_0 -706_0 -714_1" intLanes=":443_0_0 :443_5_0"/>
    <junction id=":576_9_0" type="internal" x="295.91" y="805.79" incLanes=":576_1_0 -737_0" intLanes=":576_4_0 :576_5_0 :576_6_0 :576_7_0"/>
    <junction id=":576_10_0" type="internal" x="297.40" y="805.48" incLanes=":576_2_0 -737_0 577_0" intLanes=":576_3_0 :576_7_0"/>
    <junction id=":576_11_0" type="internal" x="286.09" y="809.23" incLanes=":576_8_0 -731_0 577_0" intLanes=":576_0_0 :576_4_0"/>
    <junction id=":590_10_0" type="internal" x="365.06" y="586.82" incLanes=":590_2_0 -754_1 591_0" intLanes=":590_3_0 :590_8_0"/>
    <junction id=":590_11_0" type="internal" x="355.80" y="578.46" incLanes=":590_5_0 -742_1 -754_0 -754_1" intLanes=":590_1_0 :590_6_0 :590_6_1"/>
    <junction id=":590_12_0" type="internal" x="352.03" y="597.14" incLanes=":590_8_0 591_0" intLanes=":590_1_0 :590_2_0 :590_3_0 :590_4_0"/>
    <junction id=":590_13_0" type="internal" x="351.55" y="602.68" incLanes=":590_9_0 -742_0 591_0" intLanes=":590_0_0 :590_4_0"/>
    <junction id=":601_10_0" type="internal" x="548.60" y="220.47" incLanes=":601_5_0 -858_0 602_0" intLanes=":601_1_0 :601_6_0 :601_6_1"/>
    <junction id=":601_11_0" type="internal" x="538.78" y="235.98" incLanes=":601_8_0 -862_0" intLanes=":601_1_0 :601_2_0 :601_3_0 :601_4_0"/>
    <junction id=":601_12_0" type="internal" x="536.99" y="239.61" incLanes=":601_9_0 -858_0 -862_0" intLanes=":601_0_0 :601_4_0"/>
    <junction id=":713_11_0" type="internal" x="362.18" y="102.32" incLanes=":713_3_0 -965_0 -973_0 -973_1" intLanes=":713_4_0 :713_4_1 :713_9_0"/>
    <junction id=":713_12_0" type="internal" x="355.64" y="90.90" incLanes=":713_6_0 714_0 714_1" intLanes=":713_0_0 :713_1_0 :713_1_1 :713_9_0 :713_10_0"/>
    <junction id=":713_13_0" type="internal" x="353.32" y="86.61" incLanes=":713_7_0 -965_0 714_0 714_1" intLanes=":713_1_0 :713_1_1 :713_8_0"/>
    <junction id=":713_14_0" type="internal" x="343.64" y="98.54" incLanes=":713_10_0 -973_1 714_0" intLanes=":713_0_0 :713_6_0"/>
    <junction id=":730_11_0" type="internal" x="388.80" y="807.79" incLanes=":730_2_0 -1085_0 -1085_1 731_0 731_1" intLanes=":730_3_0 :730_3_1 :730_8_0 :730_8_1"/>
    <junction id=":730_12_0" type="internal" x="370.84" y="804.45" incLanes=":730_5_0 -1083_0" intLanes=":730_0_0 :730_1_0 :730_8_0 :730_8_1 :730_10_0"/>
    <junction id=":730_13_0" type="internal" x="361.78" y="802.94" incLanes=":730_6_0 -1083_0 -1085_0" intLanes=":730_1_0 :730_7_0"/>
    <junction id=":730_14_0" type="internal" x="371.78" y="815.33" incLanes=":730_10_0 -1083_0 731_1" intLanes=":730_0_0 :730_5_0"/>
    <junction id=":87_27_0" type="internal" x="116.48" y="477.48" incLanes=":87_4_0 -114_0 -204_1 -94_0 -96_0" intLanes=":87_5_0 :87_11_0 :87_19_0 :87_25_0"/>
    <junction id=":87_28_0" type="internal" x="120.39" y="461.66" incLanes=":87_8_0 -94_0" intLanes=":87_2_0 :87_3_0 :87_11_0 :87_12_0 :87_12_1 :87_14_0 :87_15_0 :87_16_0 :87_17_0 :87_17_1 :87_23_0 :87_24_0"/>
    <junction id=":87_29_0" type="internal" x="127.04" y="460.84" incLanes=":87_9_0 -114_0 -204_1 -94_0 88_0" intLanes=":87_3_0 :87_10_0 :87_17_0 :87_17_1 :87_24_0"/>
    <junction id=":87_30_0" type="internal" x="109.81" y="457.98" incLanes=":87_14_0 -204_0" intLanes=":87_1_0 :87_2_0 :87_7_0 :87_8_0 :87_17_0 :87_17_1 :87_19_0 :87_20_0 :87_21_0 :87_22_0 :87_23_0"/>
    <junction id=":87_31_0" type="internal" x="114.89" y="447.42" incLanes=":87_15_0 -204_0 -94_0 -96_1 88_0" intLanes=":87_2_0 :87_8_0 :87_16_0 :87_23_0"/>
    <junction id=":87_32_0" type="internal" x="99.95" y="458.58" incLanes=":87_19_0 -96_0" intLanes=":87_2_0 :87_3_0 :87_4_0 :87_5_0 :87_6_0 :87_7_0 :87_11_0 :87_12_0 :87_12_1 :87_14_0 :87_23_0 :87_24_0 :87_25_0"/>
    <junction id=":87_33_0" type="internal" x="99.22" y="458.36" incLanes=":87_20_0 -96_0" intLanes=":87_0_0 :87_1_0 :87_6_0 :87_7_0 :87_12_0 :87_12_1 :87_14_0 :87_23_0 :87_24_0 :87_25_0 :87_26_0"/>
    <junction id=":87_34_0" type="internal" x="96.84" y="457.81" incLanes=":87_21_0 -114_1 -204_0 -96_0 88_0" intLanes=":87_1_0 :87_7_0 :87_14_0 :87_22_0"/>
    <junction id=":87_35_0" type="internal" x="102.23" y="471.51" incLanes=":87_24_0 -114_0 -114_1" intLanes=":87_1_0 :87_2_0 :87_3_0 :87_7_0 :87_8_0 :87_9_0 :87_10_0 :87_11_0 :87_12_0 :87_12_1 :87_17_0 :87_17_1 :87_19_0 :87_20_0"/>
    <junction id=":87_36_0" type="internal" x="101.94" y="471.93" incLanes=":87_25_0 -114_0 -114_1" intLanes=":87_1_0 :87_2_0 :87_3_0 :87_4_0 :87_5_0 :87_6_0 :87_11_0 :87_12_0 :87_12_1 :87_19_0 :87_20_0"/>
    <junction id=":87_37_0" type="internal" x="101.06" y="473.50" incLanes=":87_26_0 -114_0 -114_1 -94_0 -96_0 88_0" intLanes=":87_0_0 :87_6_0 :87_12_0 :87_12_1 :87_20_0"/>

    <connection from="-1083" to="1085" fromLane="0" toLane="0" via=":730_0_0" tl="730" linkIndex="0" dir="r" state="O"/>
    <connection from="-1083" to="-731" fromLane="0" toLane="0" via=":730_1_0" tl="730" linkIndex="1" dir="s" state="O"/>
    <connection from="-1083" to="1083" fromLane="1" toLane="1" via=":730_2_0" tl="730" linkIndex="2" dir="t" state="o"/>
    <connection from="-1085" to="-731" fromLane="0" toLane="0" via=":730_7_0" tl="730" linkIndex="7" dir="r" state="o"/>
    <connection from="-1085" to="1083" fromLane="0" toLane="0" via=":730_8_0" tl="730" linkIndex="8" dir="l" state="o"/>
    <connection from="-1085" to="1083" fromLane="1" toLane="1" via=":730_8_1" tl="730" linkIndex="9" dir="l" state="o"/>
    <connection from="-1085" to="1085" fromLane="1" toLane="1" via=":730_10_0" tl="730" linkIndex="10" dir="t" state="o"/>
    <connection from="-114" to="96" fromLane="0" toLane="0" via=":87_10_0" tl="87" linkIndex="10" dir="r" state="O"/>
    <connection from="-114" to="-88" fromLane="0" toLane="0" via=":87_11_0" tl="87" linkIndex="11" dir="R" state="O"/>
    <connection from="-114" to="204" fromLane="0" toLane="0" via=":87_12_0" tl="87" linkIndex="12" dir="s" state="O"/>
    <connection from="-114" to="204" fromLane="1" toLane="1" via=":87_12_1" tl="87" linkIndex="13" dir="s" state="O"/>
    <connection from="-114" to="94" fromLane="1" toLane="0" via=":87_14_0" tl="87" linkIndex="14" dir="l" state="o"/>
    <connection from="-114" to="114" fromLane="1" toLane="0" via=":87_15_0" tl="87" linkIndex="15" dir="t" state="o"/>
    <connection from="-17" to="3" fromLane="0" toLane="0" via=":1_4_0" tl="1" linkIndex="4" dir="s" state="O"/>
    <connection from="-17" to="5" fromLane="1" toLane="0" via=":1_5_0" tl="1" linkIndex="5" dir="L" state="o"/>
    <connection from="-17" to="71" fromLane="1" toLane="1" via=":1_6_0" tl="1" linkIndex="6" dir="l" state="o"/>
    <connection from="-17" to="17" fromLane="1" toLane="0" via=":1_7_0" tl="1" linkIndex="7" dir="t" state="o"/>
    <connection from="-204" to="94" fromLane="0" toLane="0" via=":87_22_0" tl="87" linkIndex="22" dir="r" state="O"/>
    <connection from="-204" to="114" fromLane="0" toLane="0" via=":87_23_0" tl="87" linkIndex="23" dir="s" state="O"/>
    <connection from="-204" to="96" fromLane="1" toLane="1" via=":87_24_0" tl="87" linkIndex="24" dir="L" state="o"/>
    <connection from="-204" to="-88" fromLane="1" toLane="1" via=":87_25_0" tl="87" linkIndex="25" dir="l" state="o"/>
    <connection from="-204" to="204" fromLane="1" toLane="1" via=":87_26_0" tl="87" linkIndex="26" dir="t" state="o"/>
    <connection from="-211" to="-583" fromLane="0" toLane="0" via=":16_4_0" dir="r" state="M"/>
    <connection from="-211" to="-17" fromLane="0" toLane="0" via=":16_5_0" dir="s" state="m"/>
    <connection from="-211" to="-17" fromLane="0" toLane="1" via=":16_5_1" dir="s" state="m"/>
    <connection from="-211" to="211" fromLane="0" toLane="0" via=":16_7_0" dir="t" state="m"/>
    <connection from="-215" to="-114" fromLane="0" toLane="0" via=":113_0_0" dir="r" state="M"/>
    <connection from="-215" to="573" fromLane="0" toLane="0" via=":113_1_0" dir="s" state="M"/>
    <connection from="-215" to="573" fromLane="1" toLane="1" via=":113_1_1" dir="s" state="M"/>
    <connection from="-215" to="215" fromLane="1" toLane="0" via=":113_3_0" dir="t" state="m"/>
    <connection from="-226" to="-211" fromLane="0" toLane="0" via=":210_3_0" dir="r" state="M"/>
    <connection from="-226" to="-215" fromLane="0" toLane="1" via=":210_4_0" dir="l" state="m"/>
    <connection from="-226" to="226" fromLane="0" toLane="1" via=":210_5_0" dir="t" state="m"/>
    <connection from="-238" to="-226" fromLane="0" toLane="0" via=":225_0_0" tl="225" linkIndex="0" dir="r" state="o"/>
    <connection from="-238" to="244" fromLane="0" toLane="0" via=":225_1_0" tl="225" linkIndex="1" dir="l" state="o"/>
    <connection from="-238" to="238" fromLane="0" toLane="0" via=":225_2_0" tl="225" linkIndex="2" dir="t" state="o"/>
    <connection from="-244" to="238" fromLane="0" toLane="0" via=":225_3_0" tl="225" linkIndex="3" dir="r" state="O"/>
    <connection from="-244" to="-226" fromLane="0" toLane="0" via=":225_4_0" tl="225" linkIndex="4" dir="l" state="O"/>
    <connection from="-244" to="244" fromLane="1" toLane="0" via=":225_5_0" tl="225" linkIndex="5" dir="t" state="o"/>
    <connection from="-254" to="-238" fromLane="0" toLane="0" via=":237_0_0" tl="237" linkIndex="0" dir="r" state="o"/>
    <connection from="-254" to="286" fromLane="0" toLane="0" via=":237_1_0" tl="237" linkIndex="1" dir="s" state="o"/>
    <connection from="-254" to="286" fromLane="0" toLane="1" via=":237_1_1" tl="237" linkIndex="2" dir="s" state="o"/>
    <connection from="-254" to="276" fromLane="0" toLane="1" via=":237_3_0" tl="237" linkIndex="3" dir="l" state="o"/>
    <connection from="-254" to="254" fromLane="0" toLane="0" via=":237_4_0" tl="237" linkIndex="4" dir="t" state="o"/>
    <connection from="-276" to="254" fromLane="0" toLane="0" via=":237_5_0" tl="237" linkIndex="5" dir="r" state="O"/>
    <connection from="-276" to="-238" fromLane="0" toLane="0" via=":237_6_0" tl="237" linkIndex="6" dir="s" state="O"/>
    <connection from="-276" to="286" fromLane="1" toLane="1" via=":237_7_0" tl="237" linkIndex="7" dir="l" state="o"/>
    <connection from="-276" to="276" fromLane="1" toLane="1" via=":237_8_0" tl="237" linkIndex="8" dir="t" state="o"/>
    <connection from="-286" to="276" fromLane="0" toLane="0" via=":237_9_0" tl="237" linkIndex="9" dir="r" state="o"/>
    <connection from="-286" to="254" fromLane="0" toLane="0" via=":237_10_0" tl="237" linkIndex="10" dir="s" state="o"/>
    <connection from="-286" to="-238" fromLane="0" toLane="0" via=":237_11_0" tl="237" linkIndex="11" dir="l" state="o"/>
    <connection from="-286" to="286" fromLane="0" toLane="1" via=":237_12_0" tl="237" linkIndex="12" dir="t" state="o"/>
    <connection from="-288" to="-244" fromLane="0" toLane="0" via=":243_4_0" dir="r" state="m"/>
    <connection from="-288" to="294" fromLane="0" toLane="1" via=":243_5_0" dir="l" state="m"/>
    <connection from="-288" to="288" fromLane="0" toLane="1" via=":243_6_0" dir="t" state="m"/>
    <connection from="-294" to="288" fromLane="0" toLane="0" via=":243_7_0" dir="r" state="M"/>
    <connection from="-294" to="-244" fromLane="0" toLane="0" via=":243_8_0" dir="s" state="M"/>
    <connection from="-294" to="-244" fromLane="1" toLane="1" via=":243_8_1" dir="s" state="M"/>
    <connection from="-294" to="294" fromLane="1" toLane="1" via=":243_10_0" dir="t" state="m"/>
    <connection from="-3" to="5" fromLane="0" toLane="0" via=":1_0_0" tl="1" linkIndex="0" dir="r" state="O"/>
    <connection from="-3" to="71" fromLane="0" toLane="1" via=":1_1_0" tl="1" linkIndex="1" dir="R" state="O"/>
    <connection from="-3" to="17" fromLane="0" toLane="0" via=":1_2_0" tl="1" linkIndex="2" dir="s" state="O"/>
    <connection from="-3" to="3" fromLane="1" toLane="0" via=":1_3_0" tl="1" linkIndex="3" dir="t" state="o"/>
    <connection from="-404" to="440" fromLane="0" toLane="0" via=":253_14_0" tl="253" linkIndex="14" dir="r" state="o"/>
    <connection from="-404" to="-254" fromLane="0" toLane="0" via=":253_15_0" tl="253" linkIndex="15" dir="s" state="o"/>
    <connection from="-404" to="410" fromLane="0" toLane="1" via=":253_16_0" tl="253" linkIndex="16" dir="l" state="o"/>
    <connection from="-404" to="404" fromLane="0" toLane="0" via=":253_17_0" tl="253" linkIndex="17" dir="t" state="o"/>
    <connection from="-410" to="404" fromLane="0" toLane="0" via=":253_0_0" tl="253" linkIndex="0" dir="r" state="O"/>
    <connection from="-410" to="440" fromLane="0" toLane="0" via=":253_1_0" tl="253" linkIndex="1" dir="s" state="O"/>
    <connection from="-410" to="440" fromLane="1" toLane="1" via=":253_1_1" tl="253" linkIndex="2" dir="s" state="O"/>
    <connection from="-410" to="-254" fromLane="1" toLane="0" via=":253_3_0" tl="253" linkIndex="3" dir="l" state="o"/>
    <connection from="-410" to="410" fromLane="1" toLane="1" via=":253_4_0" tl="253" linkIndex="4" dir="t" state="o"/>
    <connection from="-440" to="-254" fromLane="0" toLane="0" via=":253_9_0" tl="253" linkIndex="9" dir="r" state="O"/>
    <connection from="-440" to="410" fromLane="0" toLane="0" via=":253_10_0" tl="253" linkIndex="10" dir="s" state="O"/>
    <connection from="-440" to="410" fromLane="1" toLane="1" via=":253_10_1" tl="253" linkIndex="11" dir="s" state="O"/>
    <connection from="-440" to="404" fromLane="1" toLane="0" via=":253_12_0" tl="253" linkIndex="12" dir="l" state="o"/>
    <connection from="-440" to="440" fromLane="1" toLane="1" via=":253_13_0" tl="253" linkIndex="13" dir="t" state="o"/>
    <connection from="-444" to="464" fromLane="0" toLane="0" via=":287_3_0" dir="r" state="m"/>
    <connection from="-444" to="-288" fromLane="0" toLane="0" via=":287_4_0" dir="l" state="m"/>
    <connection from="-444" to="444" fromLane="0" toLane="1" via=":287_5_0" dir="t" state="m"/>
    <connection from="-464" to="-288" fromLane="0" toLane="0" via=":287_0_0" dir="s" state="M"/>
    <connection from="-464" to="444" fromLane="0" toLane="1" via=":287_1_0" dir="l" state="m"/>
    <connection from="-464" to="464" fromLane="0" toLane="1" via=":287_2_0" dir="t" state="m"/>
    <connection from="-5" to="71" fromLane="0" toLane="0" via=":1_12_0" tl="1" linkIndex="12" dir="r" state="O"/>
    <connection from="-5" to="17" fromLane="0" toLane="0" via=":1_13_0" tl="1" linkIndex="13" dir="R" state="o"/>
    <connection from="-5" to="3" fromLane="0" toLane="0" via=":1_14_0" tl="1" linkIndex="14" dir="l" state="o"/>
    <connection from="-5" to="5" fromLane="0" toLane="0" via=":1_15_0" tl="1" linkIndex="15" dir="t" state="o"/>
    <connection from="-571" to="-94" fromLane="0" toLane="0" via=":93_1_0" dir="r" state="M"/>
    <connection from="-573" to="215" fromLane="0" toLane="0" via=":113_4_0" dir="s" state="M"/>
    <connection from="-573" to="-114" fromLane="0" toLane="1" via=":113_5_0" dir="l" state="m"/>
    <connection from="-573" to="573" fromLane="0" toLane="1" via=":113_6_0" dir="t" state="m"/>
    <connection from="-577" to="-3" fromLane="0" toLane="0" via=":2_0_0" dir="s" state="M"/>
    <connection from="-577" to="-3" fromLane="0" toLane="1" via=":2_0_1" dir="s" state="M"/>
    <connection from="-581" to="-410" fromLane="0" toLane="0" via=":409_0_0" dir="l" state="M"/>
    <connection from="-581" to="-410" fromLane="1" toLane="1" via=":409_0_1" dir="l" state="M"/>
    <connection from="-583" to="-440" fromLane="0" toLane="0" via=":439_4_0" tl="439" linkIndex="4" dir="s" state="O"/>
    <connection from="-583" to="-440" fromLane="1" toLane="1" via=":439_4_1" tl="439" linkIndex="5" dir="s" state="O"/>
    <connection from="-583" to="591" fromLane="1" toLane="0" via=":439_6_0" tl="439" linkIndex="6" dir="l" state="o"/>
    <connection from="-583" to="583" fromLane="1" toLane="1" via=":439_7_0" tl="439" linkIndex="7" dir="t" state="o"/>
    <connection from="-591" to="583" fromLane="0" toLane="0" via=":439_8_0" tl="439" linkIndex="8" dir="r" state="o"/>
    <connection from="-591" to="-440" fromLane="1" toLane="1" via=":439_9_0" tl="439" linkIndex="9" dir="l" state="o"/>
    <connection from="-591" to="591" fromLane="1" toLane="0" via=":439_10_0" tl="439" linkIndex="10" dir="t" state="o"/>
    <connection from="-602" to="-581" fromLane="0" toLane="0" via=":275_3_0" tl="275" linkIndex="3" dir="r" state="O"/>
    <connection from="-602" to="-276" fromLane="0" toLane="0" via=":275_4_0" tl="275" linkIndex="4" dir="s" state="O"/>
    <connection from="-602" to="-276" fromLane="1" toLane="1" via=":275_4_1" tl="275" linkIndex="5" dir="s" state="O"/>
    <connection from="-602" to="602" fromLane="1" toLane="0" via=":275_6_0" tl="275" linkIndex="6" dir="t" state="o"/>
    <connection from="-706" to="-444" fromLane="0" toLane="0" via=":443_0_0" tl="443" linkIndex="0" dir="s" state="O"/>
    <connection from="-706" to="714" fromLane="1" toLane="1" via=":443_1_0" tl="443" linkIndex="1" dir="l" state="o"/>
    <connection from="-706" to="706" fromLane="1" toLane="1" via=":443_2_0" tl="443" linkIndex="2" dir="t" state="o"/>
    <connection from="-71" to="17" fromLane="0" toLane="0" via=":1_8_0" tl="1" linkIndex="8" dir="r" state="o"/>
    <connection from="-71" to="3" fromLane="0" toLane="0" via=":1_9_0" tl="1" linkIndex="9" dir="s" state="o"/>
    <connection from="-71" to="5" fromLane="1" toLane="0" via=":1_10_0" tl="1" linkIndex="10" dir="l" state="o"/>
    <connection from="-71" to="71" fromLane="1" toLane="1" via=":1_11_0" tl="1" linkIndex="11" dir="t" state="o"/>
    <connection from="-714" to="706" fromLane="0" toLane="0" via=":443_3_0" tl="443" linkIndex="3" dir="r" state="o"/>
    <connection from="-714" to="706" fromLane="1" toLane="1" via=":443_3_1" tl="443" linkIndex="4" dir="r" state="o"/>
    <connection from="-714" to="-444" fromLane="1" toLane="0" via=":443_5_0" tl="443" linkIndex="5" dir="l" state="o"/>
    <connection from="-714" to="714" fromLane="1" toLane="1" via=":443_6_0" tl="443" linkIndex="6" dir="t" state="o"/>
    <connection from="-719" to="725" fromLane="0" toLane="0" via=":293_6_0" dir="s" state="m"/>
    <connection from="-719" to="725" fromLane="0" toLane="1" via=":293_6_1" dir="s" state="m"/>
    <connection from="-719" to="-294" fromLane="0" toLane="1" via=":293_8_0" dir="l" state="m"/>
    <connection from="-719" to="719" fromLane="0" toLane="0" via=":293_9_0" dir="t" state="m"/>
    <connection from="-725" to="-294" fromLane="0" toLane="0" via=":293_3_0" dir="r" state="M"/>
    <connection from="-725" to="719" fromLane="0" toLane="0" via=":293_4_0" dir="s" state="m"/>
    <connection from="-725" to="725" fromLane="0" toLane="1" via=":293_5_0" dir="t" state="m"/>
    <connection from="-726" to="-573" fromLane="0" toLane="0" via=":570_6_0" dir="r" state="M"/>
    <connection from="-726" to="-571" fromLane="0" toLane="0" via=":570_7_0" dir="s" state="m"/>
    <connection from="-726" to="726" fromLane="0" toLane="0" via=":570_8_0" dir="t" state="m"/>
    <connection from="-731" to="737" fromLane="0" toLane="0" via=":576_0_0" dir="r" state="M"/>
    <connection from="-731" to="-577" fromLane="0" toLane="0" via=":576_1_0" dir="l" state="m"/>
    <connection from="-731" to="731" fromLane="0" toLane="1" via=":576_2_0" dir="t" state="m"/>
    <connection from="-737" to="-577" fromLane="0" toLane="0" via=":576_6_0" dir="r" state="M"/>
    <connection from="-737" to="731" fromLane="0" toLane="1" via=":576_7_0" dir="l" state="M"/>
    <connection from="-737" to="737" fromLane="0" toLane="0" via=":576_8_0" dir="t" state="m"/>
    <connection from="-742" to="754" fromLane="0" toLane="0" via=":590_0_0" tl="590" linkIndex="0" dir="r" state="o"/>
    <connection from="-742" to="-591" fromLane="1" toLane="1" via=":590_1_0" tl="590" linkIndex="1" dir="l" state="o"/>
    <connection from="-742" to="742" fromLane="1" toLane="0" via=":590_2_0" tl="590" linkIndex="2" dir="t" state="o"/>
    <connection from="-754" to="-591" fromLane="0" toLane="0" via=":590_6_0" tl="590" linkIndex="6" dir="s" state="O"/>
    <connection from="-754" to="-591" fromLane="1" toLane="1" via=":590_6_1" tl="590" linkIndex="7" dir="s" state="O"/>
    <connection from="-754" to="742" fromLane="1" toLane="0" via=":590_8_0" tl="590" linkIndex="8" dir="l" state="o"/>
    <connection from="-754" to="754" fromLane="1" toLane="0" via=":590_9_0" tl="590" linkIndex="9" dir="t" state="o"/>
    <connection from="-858" to="-602" fromLane="0" toLane="0" via=":601_0_0" dir="r" state="M"/>
    <connection from="-858" to="862" fromLane="0" toLane="1" via=":601_1_0" dir="l" state="m"/>
    <connection from="-858" to="858" fromLane="0" toLane="0" via=":601_2_0" dir="t" state="m"/>
    <connection from="-862" to="858" fromLane="0" toLane="0" via=":601_3_0" dir="r" state="M"/>
    <connection from="-862" to="-602" fromLane="0" toLane="1" via=":601_4_0" dir="s" state="M"/>
    <connection from="-862" to="862" fromLane="0" toLane="1" via=":601_5_0" dir="t" state="m"/>
    <connection from="-88" to="-71" fromLane="0" toLane="0" via=":70_1_0" dir="s" state="M"/>
    <connection from="-88" to="-71" fromLane="1" toLane="1" via=":70_1_1" dir="s" state="M"/>
    <connection from="-94" to="114" fromLane="0" toLane="0" via=":87_16_0" tl="87" linkIndex="16" dir="r" state="o"/>
    <connection from="-94" to="96" fromLane="0" toLane="0" via=":87_17_0" tl="87" linkIndex="17" dir="s" state="o"/>
    <connection from="-94" to="96" fromLane="0" toLane="1" via=":87_17_1" tl="87" linkIndex="18" dir="s" state="o"/>
    <connection from="-94" to="-88" fromLane="0" toLane="1" via=":87_19_0" tl="87" linkIndex="19" dir="L" state="o"/>
    <connection from="-94" to="204" fromLane="0" toLane="1" via=":87_20_0" tl="87" linkIndex="20" dir="l" state="o"/>
    <connection from="-94" to="94" fromLane="0" toLane="0" via=":87_21_0" tl="87" linkIndex="21" dir="t" state="o"/>
    <connection from="-96" to="-88" fromLane="0" toLane="0" via=":87_5_0" tl="87" linkIndex="5" dir="r" state="o"/>
    <connection from="-96" to="204" fromLane="0" toLane="0" via=":87_6_0" tl="87" linkIndex="6" dir="s" state="o"/>
    <connection from="-96" to="94" fromLane="0" toLane="0" via=":87_7_0" tl="87" linkIndex="7" dir="L" state="o"/>
    <connection from="-96" to="114" fromLane="1" toLane="0" via=":87_8_0" tl="87" linkIndex="8" dir="l" state="o"/>
    <connection from="-96" to="96" fromLane="1" toLane="1" via=":87_9_0" tl="87" linkIndex="9" dir="t" state="o"/>
    <connection from="-965" to="973" fromLane="0" toLane="0" via=":713_8_0" tl="713" linkIndex="8" dir="r" state="o"/>
    <connection from="-965" to="-714" fromLane="0" toLane="1" via=":713_9_0" tl="713" linkIndex="9" dir="s" state="o"/>
    <connection from="-965" to="965" fromLane="0" toLane="0" via=":713_10_0" tl="713" linkIndex="10" dir="t" state="o"/>
    <connection from="-973" to="-714" fromLane="0" toLane="0" via=":713_4_0" tl="713" linkIndex="4" dir="s" state="O"/>
    <connection from="-973" to="-714" fromLane="1" toLane="1" via=":713_4_1" tl="713" linkIndex="5" dir="s" state="O"/>
    <connection from="-973" to="965" fromLane="1" toLane="0" via=":713_6_0" tl="713" linkIndex="6" dir="l" state="o"/>
    <connection from="-973" to="973" fromLane="1" toLane="1" via=":713_7_0" tl="713" linkIndex="7" dir="t" state="o"/>
    <connection from="1083" to="-1083" fromLane="1" toLane="1" via=":1082_0_0" dir="t" state="M"/>
    <connection from="1085" to="-1085" fromLane="1" toLane="1" via=":1084_0_0" dir="t" state="M"/>
    <connection from="114" to="573" fromLane="0" toLane="0" via=":113_7_0" dir="r" state="m"/>
    <connection from="114" to="215" fromLane="0" toLane="0" via=":113_8_0" dir="l" state="m"/>
    <connection from="114" to="-114" fromLane="0" toLane="1" via=":113_9_0" dir="t" state="m"/>
    <connection from="17" to="211" fromLane="0" toLane="0" via=":16_8_0" dir="s" state="m"/>
    <connection from="17" to="-583" fromLane="0" toLane="1" via=":16_9_0" dir="l" state="m"/>
    <connection from="17" to="-17" fromLane="0" toLane="1" via=":16_10_0" dir="t" state="m"/>
    <connection from="204" to="-204" fromLane="1" toLane="1" via=":203_0_0" dir="t" state="M"/>
    <connection from="211" to="-215" fromLane="0" toLane="0" via=":210_0_0" dir="r" state="M"/>
    <connection from="211" to="226" fromLane="0" toLane="1" via=":210_1_0" dir="l" state="M"/>
    <connection from="211" to="-211" fromLane="0" toLane="0" via=":210_2_0" dir="t" state="m"/>
    <connection from="215" to="226" fromLane="0" toLane="0" via=":210_6_0" dir="r" state="M"/>
    <connection from="215" to="-211" fromLane="0" toLane="0" via=":210_7_0" dir="l" state="m"/>
    <connection from="215" to="-215" fromLane="0" toLane="1" via=":210_8_0" dir="t" state="m"/>
    <connection from="226" to="244" fromLane="0" toLane="0" via=":225_6_0" tl="225" linkIndex="6" dir="r" state="O"/>
    <connection from="226" to="238" fromLane="1" toLane="0" via=":225_7_0" tl="225" linkIndex="7" dir="l" state="o"/>
    <connection from="226" to="-226" fromLane="1" toLane="0" via=":225_8_0" tl="225" linkIndex="8" dir="t" state="o"/>
    <connection from="238" to="286" fromLane="0" toLane="0" via=":237_13_0" tl="237" linkIndex="13" dir="r" state="O"/>
    <connection from="238" to="276" fromLane="0" toLane="0" via=":237_14_0" tl="237" linkIndex="14" dir="s" state="O"/>
    <connection from="238" to="276" fromLane="0" toLane="1" via=":237_14_1" tl="237" linkIndex="15" dir="s" state="O"/>
    <connection from="238" to="254" fromLane="0" toLane="0" via=":237_16_0" tl="237" linkIndex="16" dir="l" state="o"/>
    <connection from="238" to="-238" fromLane="0" toLane="0" via=":237_17_0" tl="237" linkIndex="17" dir="t" state="o"/>
    <connection from="244" to="294" fromLane="0" toLane="0" via=":243_0_0" dir="s" state="M"/>
    <connection from="244" to="294" fromLane="0" toLane="1" via=":243_0_1" dir="s" state="M"/>
    <connection from="244" to="288" fromLane="0" toLane="1" via=":243_2_0" dir="l" state="m"/>
    <connection from="244" to="-244" fromLane="0" toLane="1" via=":243_3_0" dir="t" state="m"/>
    <connection from="254" to="410" fromLane="0" toLane="0" via=":253_5_0" tl="253" linkIndex="5" dir="r" state="o"/>
    <connection from="254" to="404" fromLane="0" toLane="0" via=":253_6_0" tl="253" linkIndex="6" dir="s" state="o"/>
    <connection from="254" to="440" fromLane="0" toLane="1" via=":253_7_0" tl="253" linkIndex="7" dir="l" state="o"/>
    <connection from="254" to="-254" fromLane="0" toLane="0" via=":253_8_0" tl="253" linkIndex="8" dir="t" state="o"/>
    <connection from="276" to="602" fromLane="0" toLane="0" via=":275_7_0" tl="275" linkIndex="7" dir="s" state="O"/>
    <connection from="276" to="-581" fromLane="1" toLane="1" via=":275_8_0" tl="275" linkIndex="8" dir="l" state="o"/>
    <connection from="276" to="-276" fromLane="1" toLane="1" via=":275_9_0" tl="275" linkIndex="9" dir="t" state="o"/>
    <connection from="286" to="-286" fromLane="1" toLane="0" via=":285_0_0" dir="t" state="M"/>
    <connection from="288" to="444" fromLane="0" toLane="0" via=":287_6_0" dir="r" state="M"/>
    <connection from="288" to="464" fromLane="0" toLane="0" via=":287_7_0" dir="s" state="M"/>
    <connection from="288" to="464" fromLane="1" toLane="1" via=":287_7_1" dir="s" state="M"/>
    <connection from="288" to="-288" fromLane="1" toLane="0" via=":287_9_0" dir="t" state="m"/>
    <connection from="294" to="719" fromLane="0" toLane="0" via=":293_0_0" dir="r" state="M"/>
    <connection from="294" to="725" fromLane="1" toLane="1" via=":293_1_0" dir="l" state="M"/>
    <connection from="294" to="-294" fromLane="1" toLane="1" via=":293_2_0" dir="t" state="m"/>
    <connection from="3" to="577" fromLane="0" toLane="0" via=":2_2_0" dir="s" state="M"/>
    <connection from="404" to="-742" fromLane="0" toLane="0" via=":403_0_0" dir="l" state="M"/>
    <connection from="404" to="-742" fromLane="0" toLane="1" via=":403_0_1" dir="l" state="M"/>
    <connection from="410" to="581" fromLane="0" toLane="0" via=":409_2_0" dir="r" state="M"/>
    <connection from="410" to="581" fromLane="1" toLane="1" via=":409_2_1" dir="r" state="M"/>
    <connection from="440" to="591" fromLane="0" toLane="0" via=":439_0_0" tl="439" linkIndex="0" dir="r" state="O"/>
    <connection from="440" to="583" fromLane="0" toLane="0" via=":439_1_0" tl="439" linkIndex="1" dir="s" state="O"/>
    <connection from="440" to="583" fromLane="1" toLane="1" via=":439_1_1" tl="439" linkIndex="2" dir="s" state="O"/>
    <connection from="440" to="-440" fromLane="1" toLane="1" via=":439_3_0" tl="439" linkIndex="3" dir="t" state="o"/>
    <connection from="444" to="714" fromLane="0" toLane="0" via=":443_7_0" tl="443" linkIndex="7" dir="r" state="O"/>
    <connection from="444" to="706" fromLane="0" toLane="0" via=":443_8_0" tl="443" linkIndex="8" dir="s" state="O"/>
    <connection from="444" to="706" fromLane="1" toLane="1" via=":443_8_1" tl="443" linkIndex="9" dir="s" state="O"/>
    <connection from="444" to="-444" fromLane="1" toLane="0" via=":443_10_0" tl="443" linkIndex="10" dir="t" state="o"/>
    <connection from="464" to="-464" fromLane="1" toLane="0" via=":463_0_0" dir="t" state="M"/>
    <connection from="5" to="-5" fromLane="0" toLane="0" via=":4_0_0" dir="t" state="M"/>
    <connection from="571" to="726" fromLane="0" toLane="0" via=":570_0_0" dir="s" state="m"/>
    <connection from="571" to="-573" fromLane="0" toLane="0" via=":570_1_0" dir="l" state="m"/>
    <connection from="571" to="-571" fromLane="0" toLane="0" via=":570_2_0" dir="t" state="m"/>
    <connection from="573" to="-571" fromLane="0" toLane="0" via=":570_3_0" dir="r" state="M"/>
    <connection from="573" to="726" fromLane="0" toLane="0" via=":570_4_0" dir="l" state="M"/>
    <connection from="573" to="-573" fromLane="1" toLane="0" via=":570_5_0" dir="t" state="m"/>
    <connection from="577" to="731" fromLane="0" toLane="0" via=":576_3_0" dir="r" state="M"/>
    <connection from="577" to="737" fromLane="0" toLane="0" via=":576_4_0" dir="l" state="m"/>
    <connection from="577" to="-577" fromLane="0" toLane="0" via=":576_5_0" dir="t" state="m"/>
    <connection from="581" to="-276" fromLane="0" toLane="0" via=":275_0_0" tl="275" linkIndex="0" dir="r" state="o"/>
    <connection from="581" to="602" fromLane="1" toLane="0" via=":275_1_0" tl="275" linkIndex="1" dir="l" state="o"/>
    <connection from="581" to="-581" fromLane="1" toLane="1" via=":275_2_0" tl="275" linkIndex="2" dir="t" state="o"/>
    <connection from="583" to="-17" fromLane="0" toLane="0" via=":16_0_0" dir="r" state="M"/>
    <connection from="583" to="-17" fromLane="1" toLane="1" via=":16_0_1" dir="r" state="M"/>
    <connection from="583" to="211" fromLane="1" toLane="0" via=":16_2_0" dir="l" state="M"/>
    <connection from="583" to="-583" fromLane="1" toLane="1" via=":16_3_0" dir="t" state="m"/>
    <connection from="591" to="742" fromLane="0" toLane="0" via=":590_3_0" tl="590" linkIndex="3" dir="r" state="O"/>
    <connection from="591" to="754" fromLane="0" toLane="0" via=":590_4_0" tl="590" linkIndex="4" dir="s" state="O"/>
    <connection from="591" to="-591" fromLane="0" toLane="1" via=":590_5_0" tl="590" linkIndex="5" dir="t" state="o"/>
    <connection from="602" to="862" fromLane="0" toLane="0" via=":601_6_0" dir="s" state="M"/>
    <connection from="602" to="862" fromLane="0" toLane="1" via=":601_6_1" dir="s" state="M"/>
    <connection from="602" to="858" fromLane="0" toLane="0" via=":601_8_0" dir="l" state="m"/>
    <connection from="602" to="-602" fromLane="0" toLane="1" via=":601_9_0" dir="t" state="m"/>
    <connection from="706" to="-706" fromLane="1" toLane="1" via=":705_0_0" dir="t" state="M"/>
    <connection from="71" to="88" fromLane="0" toLane="0" via=":70_0_0" dir="s" state="M"/>
    <connection from="714" to="965" fromLane="0" toLane="0" via=":713_0_0" tl="713" linkIndex="0" dir="R" state="O"/>
    <connection from="714" to="973" fromLane="0" toLane="0" via=":713_1_0" tl="713" linkIndex="1" dir="s" state="O"/>
    <connection from="714" to="973" fromLane="1" toLane="1" via=":713_1_1" tl="713" linkIndex="2" dir="s" state="O"/>
    <connection from="714" to="-714" fromLane="1" toLane="1" via=":713_3_0" tl="713" linkIndex="3" dir="t" state="o"/>
    <connection from="719" to="-726" fromLane="0" toLane="0" via=":718_0_0" dir="s" state="M"/>
    <connection from="725" to="-965" fromLane="0" toLane="0" via=":724_1_0" dir="s" state="M"/>
    <connection from="726" to="-719" fromLane="0" toLane="0" via=":718_1_0" dir="s" state="M"/>
    <connection from="731" to="1083" fromLane="0" toLane="0" via=":730_3_0" tl="730" linkIndex="3" dir="s" state="O"/>
    <connection from="731" to="1083" fromLane="1" toLane="1" via=":730_3_1" tl="730" linkIndex="4" dir="s" state="O"/>
    <connection from="731" to="1085" fromLane="1" toLane="1" via=":730_5_0" tl="730" linkIndex="5" dir="l" state="o"/>
    <connection from="731" to="-731" fromLane="1" toLane="0" via=":730_6_0" tl="730" linkIndex="6" dir="t" state="o"/>
    <connection from="737" to="-737" fromLane="0" toLane="0" via=":736_0_0" dir="t" state="M"/>
    <connection from="742" to="-404" fromLane="0" toLane="0" via=":403_2_0" dir="r" state="M"/>
    <connection from="754" to="-754" fromLane="0" toLane="1" via=":753_0_0" dir="t" state="M"/>
    <connection from="858" to="-858" fromLane="0" toLane="0" via=":857_0_0" dir="t" state="M"/>
    <connection from="862" to="-862" fromLane="1" toLane="0" via=":861_0_0" dir="t" state="M"/>
    <connection from="88" to="204" fromLane="0" toLane="0" via=":87_0_0" tl="87" linkIndex="0" dir="r" state="o"/>
    <connection from="88" to="94" fromLane="0" toLane="0" via=":87_1_0" tl="87" linkIndex="1" dir="R" state="o"/>
    <connection from="88" to="114" fromLane="0" toLane="0" via=":87_2_0" tl="87" linkIndex="2" dir="s" state="o"/>
    <connection from="88" to="96" fromLane="0" toLane="1" via=":87_3_0" tl="87" linkIndex="3" dir="l" state="o"/>
    <connection from="88" to="-88" fromLane="0" toLane="1" via=":87_4_0" tl="87" linkIndex="4" dir="t" state="o"/>
    <connection from="94" to="571" fromLane="0" toLane="0" via=":93_0_0" dir="l" state="M"/>
    <connection from="96" to="-96" fromLane="1" toLane="1" via=":95_0_0" dir="t" state="M"/>
    <connection from="965" to="-725" fromLane="0" toLane="0" via=":724_0_0" dir="s" state="M"/>
    <connection from="973" to="-973" fromLane="1" toLane="1" via=":972_0_0" dir="t" state="M"/>

    <connection from=":1_0" to="5" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":1_1" to="71" fromLane="0" toLane="1" dir="R" state="M"/>
    <connection from=":1_2" to="17" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1_3" to="3" fromLane="0" toLane="0" via=":1_16_0" dir="t" state="m"/>
    <connection from=":1_16" to="3" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":1_4" to="3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1_5" to="5" fromLane="0" toLane="0" dir="L" state="M"/>
    <connection from=":1_6" to="71" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":1_7" to="17" fromLane="0" toLane="0" via=":1_17_0" dir="t" state="m"/>
    <connection from=":1_17" to="17" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":1_8" to="17" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":1_9" to="3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1_10" to="5" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":1_11" to="71" fromLane="0" toLane="1" via=":1_18_0" dir="t" state="m"/>
    <connection from=":1_18" to="71" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":1_12" to="71" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":1_13" to="17" fromLane="0" toLane="0" dir="R" state="M"/>
    <connection from=":1_14" to="3" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":1_15" to="5" fromLane="0" toLane="0" via=":1_19_0" dir="t" state="m"/>
    <connection from=":1_19" to="5" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":1082_0" to="-1083" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":1084_0" to="-1085" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":113_0" to="-114" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":113_1" to="573" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":113_1" to="573" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":113_3" to="215" fromLane="0" toLane="0" via=":113_10_0" dir="t" state="m"/>
    <connection from=":113_10" to="215" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":113_4" to="215" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":113_5" to="-114" fromLane="0" toLane="1" via=":113_11_0" dir="l" state="m"/>
    <connection from=":113_11" to="-114" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":113_6" to="573" fromLane="0" toLane="1" via=":113_12_0" dir="t" state="m"/>
    <connection from=":113_12" to="573" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":113_7" to="573" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":113_8" to="215" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":113_9" to="-114" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":16_0" to="-17" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":16_0" to="-17" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from=":16_2" to="211" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":16_3" to="-583" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":16_4" to="-583" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":16_5" to="-17" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":16_5" to="-17" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":16_7" to="211" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":16_8" to="211" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":16_9" to="-583" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":16_10" to="-17" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":2_0" to="-3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":2_0" to="-3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":2_2" to="577" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":203_0" to="-204" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":210_0" to="-215" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":210_1" to="226" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":210_2" to="-211" fromLane="0" toLane="0" via=":210_9_0" dir="t" state="m"/>
    <connection from=":210_9" to="-211" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":210_3" to="-211" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":210_4" to="-215" fromLane="0" toLane="1" via=":210_10_0" dir="l" state="m"/>
    <connection from=":210_10" to="-215" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":210_5" to="226" fromLane="0" toLane="1" via=":210_11_0" dir="t" state="m"/>
    <connection from=":210_11" to="226" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":210_6" to="226" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":210_7" to="-211" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":210_8" to="-215" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":225_0" to="-226" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":225_1" to="244" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":225_2" to="238" fromLane="0" toLane="0" via=":225_9_0" dir="t" state="m"/>
    <connection from=":225_9" to="238" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":225_3" to="238" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":225_4" to="-226" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":225_5" to="244" fromLane="0" toLane="0" via=":225_10_0" dir="t" state="m"/>
    <connection from=":225_10" to="244" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":225_6" to="244" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":225_7" to="238" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":225_8" to="-226" fromLane="0" toLane="0" via=":225_11_0" dir="t" state="m"/>
    <connection from=":225_11" to="-226" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":237_0" to="-238" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":237_1" to="286" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":237_1" to="286" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":237_3" to="276" fromLane="0" toLane="1" via=":237_18_0" dir="l" state="m"/>
    <connection from=":237_18" to="276" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":237_4" to="254" fromLane="0" toLane="0" via=":237_19_0" dir="t" state="m"/>
    <connection from=":237_19" to="254" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":237_5" to="254" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":237_6" to="-238" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":237_7" to="286" fromLane="0" toLane="1" via=":237_20_0" dir="l" state="m"/>
    <connection from=":237_20" to="286" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":237_8" to="276" fromLane="0" toLane="1" via=":237_21_0" dir="t" state="m"/>
    <connection from=":237_21" to="276" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":237_9" to="276" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":237_10" to="254" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":237_11" to="-238" fromLane="0" toLane="0" via=":237_22_0" dir="l" state="m"/>
    <connection from=":237_22" to="-238" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":237_12" to="286" fromLane="0" toLane="1" via=":237_23_0" dir="t" state="m"/>
    <connection from=":237_23" to="286" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":237_13" to="286" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":237_14" to="276" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":237_14" to="276" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":237_16" to="254" fromLane="0" toLane="0" via=":237_24_0" dir="l" state="m"/>
    <connection from=":237_24" to="254" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":237_17" to="-238" fromLane="0" toLane="0" via=":237_25_0" dir="t" state="m"/>
    <connection from=":237_25" to="-238" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":243_0" to="294" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":243_0" to="294" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":243_2" to="288" fromLane="0" toLane="1" via=":243_11_0" dir="l" state="m"/>
    <connection from=":243_11" to="288" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":243_3" to="-244" fromLane="0" toLane="1" via=":243_12_0" dir="t" state="m"/>
    <connection from=":243_12" to="-244" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":243_4" to="-244" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":243_5" to="294" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":243_6" to="288" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":243_7" to="288" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":243_8" to="-244" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":243_8" to="-244" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":243_10" to="294" fromLane="0" toLane="1" via=":243_13_0" dir="t" state="m"/>
    <connection from=":243_13" to="294" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":253_0" to="404" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":253_1" to="440" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":253_1" to="440" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":253_3" to="-254" fromLane="0" toLane="0" via=":253_18_0" dir="l" state="m"/>
    <connection from=":253_18" to="-254" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":253_4" to="410" fromLane="0" toLane="1" via=":253_19_0" dir="t" state="m"/>
    <connection from=":253_19" to="410" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":253_5" to="410" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":253_6" to="404" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":253_7" to="440" fromLane="0" toLane="1" via=":253_20_0" dir="l" state="m"/>
    <connection from=":253_20" to="440" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":253_8" to="-254" fromLane="0" toLane="0" via=":253_21_0" dir="t" state="m"/>
    <connection from=":253_21" to="-254" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":253_9" to="-254" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":253_10" to="410" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":253_10" to="410" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":253_12" to="404" fromLane="0" toLane="0" via=":253_22_0" dir="l" state="m"/>
    <connection from=":253_22" to="404" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":253_13" to="440" fromLane="0" toLane="1" via=":253_23_0" dir="t" state="m"/>
    <connection from=":253_23" to="440" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":253_14" to="440" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":253_15" to="-254" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":253_16" to="410" fromLane="0" toLane="1" via=":253_24_0" dir="l" state="m"/>
    <connection from=":253_24" to="410" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":253_17" to="404" fromLane="0" toLane="0" via=":253_25_0" dir="t" state="m"/>
    <connection from=":253_25" to="404" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":275_0" to="-276" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":275_1" to="602" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":275_2" to="-581" fromLane="0" toLane="1" via=":275_10_0" dir="t" state="m"/>
    <connection from=":275_10" to="-581" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":275_3" to="-581" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":275_4" to="-276" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":275_4" to="-276" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":275_6" to="602" fromLane="0" toLane="0" via=":275_11_0" dir="t" state="m"/>
    <connection from=":275_11" to="602" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":275_7" to="602" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":275_8" to="-581" fromLane="0" toLane="1" via=":275_12_0" dir="l" state="m"/>
    <connection from=":275_12" to="-581" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":275_9" to="-276" fromLane="0" toLane="1" via=":275_13_0" dir="t" state="m"/>
    <connection from=":275_13" to="-276" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":285_0" to="-286" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":287_0" to="-288" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":287_1" to="444" fromLane="0" toLane="1" via=":287_10_0" dir="l" state="m"/>
    <connection from=":287_10" to="444" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":287_2" to="464" fromLane="0" toLane="1" via=":287_11_0" dir="t" state="m"/>
    <connection from=":287_11" to="464" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":287_3" to="464" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":287_4" to="-288" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":287_5" to="444" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":287_6" to="444" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":287_7" to="464" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":287_7" to="464" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":287_9" to="-288" fromLane="0" toLane="0" via=":287_12_0" dir="t" state="m"/>
    <connection from=":287_12" to="-288" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":293_0" to="719" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":293_1" to="725" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":293_2" to="-294" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":293_3" to="-294" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":293_4" to="719" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":293_5" to="725" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":293_6" to="725" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":293_6" to="725" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":293_8" to="-294" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":293_9" to="719" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":4_0" to="-5" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":403_0" to="-742" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":403_0" to="-742" fromLane="1" toLane="1" dir="l" state="M"/>
    <connection from=":403_2" to="-404" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":409_0" to="-410" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":409_0" to="-410" fromLane="1" toLane="1" dir="l" state="M"/>
    <connection from=":409_2" to="581" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":409_2" to="581" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from=":439_0" to="591" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":439_1" to="583" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":439_1" to="583" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":439_3" to="-440" fromLane="0" toLane="1" via=":439_11_0" dir="t" state="m"/>
    <connection from=":439_11" to="-440" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":439_4" to="-440" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":439_4" to="-440" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":439_6" to="591" fromLane="0" toLane="0" via=":439_12_0" dir="l" state="m"/>
    <connection from=":439_12" to="591" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":439_7" to="583" fromLane="0" toLane="1" via=":439_13_0" dir="t" state="m"/>
    <connection from=":439_13" to="583" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":439_8" to="583" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":439_9" to="-440" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":439_10" to="591" fromLane="0" toLane="0" via=":439_14_0" dir="t" state="m"/>
    <connection from=":439_14" to="591" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":443_0" to="-444" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":443_1" to="714" fromLane="0" toLane="1" via=":443_11_0" dir="l" state="m"/>
    <connection from=":443_11" to="714" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":443_2" to="706" fromLane="0" toLane="1" via=":443_12_0" dir="t" state="m"/>
    <connection from=":443_12" to="706" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":443_3" to="706" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":443_3" to="706" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from=":443_5" to="-444" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":443_6" to="714" fromLane="0" toLane="1" via=":443_13_0" dir="t" state="m"/>
    <connection from=":443_13" to="714" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":443_7" to="714" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":443_8" to="706" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":443_8" to="706" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":443_10" to="-444" fromLane="0" toLane="0" via=":443_14_0" dir="t" state="m"/>
    <connection from=":443_14" to="-444" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":463_0" to="-464" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":570_0" to="726" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":570_1" to="-573" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":570_2" to="-571" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":570_3" to="-571" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":570_4" to="726" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":570_5" to="-573" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":570_6" to="-573" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":570_7" to="-571" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":570_8" to="726" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":576_0" to="737" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":576_1" to="-577" fromLane="0" toLane="0" via=":576_9_0" dir="l" state="m"/>
    <connection from=":576_9" to="-577" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":576_2" to="731" fromLane="0" toLane="1" via=":576_10_0" dir="t" state="m"/>
    <connection from=":576_10" to="731" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":576_3" to="731" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":576_4" to="737" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":576_5" to="-577" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":576_6" to="-577" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":576_7" to="731" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":576_8" to="737" fromLane="0" toLane="0" via=":576_11_0" dir="t" state="m"/>
    <connection from=":576_11" to="737" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":590_0" to="754" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":590_1" to="-591" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":590_2" to="742" fromLane="0" toLane="0" via=":590_10_0" dir="t" state="m"/>
    <connection from=":590_10" to="742" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":590_3" to="742" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":590_4" to="754" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":590_5" to="-591" fromLane="0" toLane="1" via=":590_11_0" dir="t" state="m"/>
    <connection from=":590_11" to="-591" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":590_6" to="-591" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":590_6" to="-591" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":590_8" to="742" fromLane="0" toLane="0" via=":590_12_0" dir="l" state="m"/>
    <connection from=":590_12" to="742" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":590_9" to="754" fromLane="0" toLane="0" via=":590_13_0" dir="t" state="m"/>
    <connection from=":590_13" to="754" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":601_0" to="-602" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":601_1" to="862" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":601_2" to="858" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":601_3" to="858" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":601_4" to="-602" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":601_5" to="862" fromLane="0" toLane="1" via=":601_10_0" dir="t" state="m"/>
    <connection from=":601_10" to="862" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":601_6" to="862" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":601_6" to="862" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":601_8" to="858" fromLane="0" toLane="0" via=":601_11_0" dir="l" state="m"/>
    <connection from=":601_11" to="858" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":601_9" to="-602" fromLane="0" toLane="1" via=":601_12_0" dir="t" state="m"/>
    <connection from=":601_12" to="-602" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":70_0" to="88" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":70_1" to="-71" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":70_1" to="-71" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":705_0" to="-706" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":713_0" to="965" fromLane="0" toLane="0" dir="R" state="M"/>
    <connection from=":713_1" to="973" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":713_1" to="973" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":713_3" to="-714" fromLane="0" toLane="1" via=":713_11_0" dir="t" state="m"/>
    <connection from=":713_11" to="-714" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":713_4" to="-714" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":713_4" to="-714" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":713_6" to="965" fromLane="0" toLane="0" via=":713_12_0" dir="l" state="m"/>
    <connection from=":713_12" to="965" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":713_7" to="973" fromLane="0" toLane="1" via=":713_13_0" dir="t" state="m"/>
    <connection from=":713_13" to="973" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":713_8" to="973" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":713_9" to="-714" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":713_10" to="965" fromLane="0" toLane="0" via=":713_14_0" dir="t" state="m"/>
    <connection from=":713_14" to="965" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":718_0" to="-726" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":718_1" to="-719" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":724_0" to="-725" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":724_1" to="-965" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":730_0" to="1085" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":730_1" to="-731" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":730_2" to="1083" fromLane="0" toLane="1" via=":730_11_0" dir="t" state="m"/>
    <connection from=":730_11" to="1083" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":730_3" to="1083" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":730_3" to="1083" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":730_5" to="1085" fromLane="0" toLane="1" via=":730_12_0" dir="l" state="m"/>
    <connection from=":730_12" to="1085" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":730_6" to="-731" fromLane="0" toLane="0" via=":730_13_0" dir="t" state="m"/>
    <connection from=":730_13" to="-731" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":730_7" to="-731" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":730_8" to="1083" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":730_8" to="1083" fromLane="1" toLane="1" dir="l" state="M"/>
    <connection from=":730_10" to="1085" fromLane="0" toLane="1" via=":730_14_0" dir="t" state="m"/>
    <connection from=":730_14" to="1085" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":736_0" to="-737" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":753_0" to="-754" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":857_0" to="-858" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":861_0" to="-862" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":87_0" to="204" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":87_1" to="94" fromLane="0" toLane="0" dir="R" state="M"/>
    <connection from=":87_2" to="114" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":87_3" to="96" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":87_4" to="-88" fromLane="0" toLane="1" via=":87_27_0" dir="t" state="m"/>
    <connection from=":87_27" to="-88" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":87_5" to="-88" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":87_6" to="204" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":87_7" to="94" fromLane="0" toLane="0" dir="L" state="M"/>
    <connection from=":87_8" to="114" fromLane="0" toLane="0" via=":87_28_0" dir="l" state="m"/>
    <connection from=":87_28" to="114" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":87_9" to="96" fromLane="0" toLane="1" via=":87_29_0" dir="t" state="m"/>
    <connection from=":87_29" to="96" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":87_10" to="96" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":87_11" to="-88" fromLane="0" toLane="0" dir="R" state="M"/>
    <connection from=":87_12" to="204" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":87_12" to="204" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":87_14" to="94" fromLane="0" toLane="0" via=":87_30_0" dir="l" state="m"/>
    <connection from=":87_30" to="94" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":87_15" to="114" fromLane="0" toLane="0" via=":87_31_0" dir="t" state="m"/>
    <connection from=":87_31" to="114" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":87_16" to="114" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":87_17" to="96" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":87_17" to="96" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":87_19" to="-88" fromLane="0" toLane="1" via=":87_32_0" dir="L" state="m"/>
    <connection from=":87_32" to="-88" fromLane="0" toLane="1" dir="L" state="M"/>
    <connection from=":87_20" to="204" fromLane="0" toLane="1" via=":87_33_0" dir="l" state="m"/>
    <connection from=":87_33" to="204" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":87_21" to="94" fromLane="0" toLane="0" via=":87_34_0" dir="t" state="m"/>
    <connection from=":87_34" to="94" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from=":87_22" to="94" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":87_23" to="114" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":87_24" to="96" fromLane="0" toLane="1" via=":87_35_0" dir="L" state="m"/>
    <connection from=":87_35" to="96" fromLane="0" toLane="1" dir="L" state="M"/>
    <connection from=":87_25" to="-88" fromLane="0" toLane="1" via=":87_36_0" dir="l" state="m"/>
    <connection from=":87_36" to="-88" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":87_26" to="204" fromLane="0" toLane="1" via=":87_37_0" dir="t" state="m"/>
    <connection from=":87_37" to="204" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":93_0" to="571" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":93_1" to="-94" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":95_0" to="-96" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from=":972_0" to="-973" fromLane="0" toLane="1" dir="t" state="M"/>

</net>
