#version 330

in float v_TEXCOORD3;
in vec4 v_COLOR0;
in vec3 v_TEXCOORD1;
in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = vec4(v_TEXCOORD0, v_TEXCOORD1.z, v_TEXCOORD3) * v_COLOR0;
}

