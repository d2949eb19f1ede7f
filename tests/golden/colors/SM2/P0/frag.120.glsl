#version 120

varying vec4 v_COLOR0;
varying vec4 v_COLOR1;
varying float v_FOG0;

void main()
{
    gl_FragData[0] = mix(v_COLOR0 + v_COLOR1, vec4(0.5, 0.5, 0.5, 1.0), vec4(v_FOG0));
    gl_FragDepth = v_FOG0;
}

