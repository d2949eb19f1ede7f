#version 120

varying float v_TEXCOORD3;
varying vec4 v_COLOR0;
varying vec3 v_TEXCOORD1;
varying vec2 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = vec4(v_TEXCOORD0, v_TEXCOORD1.z, v_TEXCOORD3) * v_COLOR0;
}

